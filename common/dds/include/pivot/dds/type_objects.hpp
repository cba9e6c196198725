#pragma once
// Runtime types (pivot/tap/type_model.hpp) from the XTypes type information that Cyclone DDS
// publishes with every endpoint: the complete TypeObjects are fetched with dds_get_typeobj
// (type lookup service) and cached by type identifier.
#include <dds/dds.h>

#include <map>
#include <string>

#include "pivot/tap/type_model.hpp"

struct DDS_XTypes_TypeIdentifier;
struct DDS_XTypes_CompleteTypeObject;

namespace pivot::tap {

class TypeResolver {
 public:
  explicit TypeResolver(dds_entity_t participant) : participant_(participant) {}
  // The root type of an endpoint's type information; throws std::runtime_error if the type
  // objects cannot be fetched or use constructs the decoder does not know (unions, maps).
  TypePtr resolve(const dds_typeinfo_t* info);

 private:
  TypePtr from_id(const DDS_XTypes_TypeIdentifier& id);
  TypePtr from_object(const DDS_XTypes_CompleteTypeObject& o);
  dds_entity_t participant_;
  std::map<std::string, TypePtr> cache_;  // equivalence hash -> type
};

}  // namespace pivot::tap
