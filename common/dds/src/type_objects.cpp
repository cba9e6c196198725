#include "pivot/dds/type_objects.hpp"

#include <dds/ddsi/ddsi_xt_typeinfo.h>

#include <stdexcept>

namespace pivot::tap {
namespace {

bool primitive_kind(std::uint8_t d, Kind& k) {
  switch (d) {
    case DDS_XTypes_TK_BOOLEAN: k = Kind::Bool; return true;
    case DDS_XTypes_TK_BYTE: k = Kind::Octet; return true;
    case DDS_XTypes_TK_CHAR8: k = Kind::Char; return true;
    case DDS_XTypes_TK_INT16: k = Kind::Int16; return true;
    case DDS_XTypes_TK_UINT16: k = Kind::UInt16; return true;
    case DDS_XTypes_TK_INT32: k = Kind::Int32; return true;
    case DDS_XTypes_TK_UINT32: k = Kind::UInt32; return true;
    case DDS_XTypes_TK_INT64: k = Kind::Int64; return true;
    case DDS_XTypes_TK_UINT64: k = Kind::UInt64; return true;
    case DDS_XTypes_TK_FLOAT32: k = Kind::Float32; return true;
    case DDS_XTypes_TK_FLOAT64: k = Kind::Float64; return true;
    default: return false;
  }
}

}  // namespace

TypePtr TypeResolver::resolve(const dds_typeinfo_t* info) {
  const auto* x = reinterpret_cast<const DDS_XTypes_TypeInformation*>(info);
  return from_id(x->complete.typeid_with_size.type_id);
}

TypePtr TypeResolver::from_id(const DDS_XTypes_TypeIdentifier& id) {
  Kind k;
  if (primitive_kind(id._d, k)) return primitive(k);
  switch (id._d) {
    case DDS_XTypes_TI_STRING8_SMALL: return string_type(id._u.string_sdefn.bound);
    case DDS_XTypes_TI_STRING8_LARGE: return string_type(id._u.string_ldefn.bound);
    case DDS_XTypes_TI_PLAIN_SEQUENCE_SMALL: return sequence_of(from_id(*id._u.seq_sdefn.element_identifier), id._u.seq_sdefn.bound);
    case DDS_XTypes_TI_PLAIN_SEQUENCE_LARGE: return sequence_of(from_id(*id._u.seq_ldefn.element_identifier), id._u.seq_ldefn.bound);
    case DDS_XTypes_TI_PLAIN_ARRAY_SMALL: {
      std::vector<std::uint32_t> dims(id._u.array_sdefn.array_bound_seq._buffer,
                                      id._u.array_sdefn.array_bound_seq._buffer + id._u.array_sdefn.array_bound_seq._length);
      return array_of(from_id(*id._u.array_sdefn.element_identifier), dims);
    }
    case DDS_XTypes_TI_PLAIN_ARRAY_LARGE: {
      std::vector<std::uint32_t> dims(id._u.array_ldefn.array_bound_seq._buffer,
                                      id._u.array_ldefn.array_bound_seq._buffer + id._u.array_ldefn.array_bound_seq._length);
      return array_of(from_id(*id._u.array_ldefn.element_identifier), dims);
    }
    case DDS_XTypes_EK_COMPLETE: {
      const std::string key(reinterpret_cast<const char*>(id._u.equivalence_hash), sizeof id._u.equivalence_hash);
      if (auto it = cache_.find(key); it != cache_.end()) return it->second;
      dds_typeobj_t* obj = nullptr;
      const dds_return_t rc = dds_get_typeobj(participant_, reinterpret_cast<const dds_typeid_t*>(&id), DDS_SECS(5), &obj);
      if (rc < 0) throw std::runtime_error(std::string("cannot fetch a type object (type lookup): ") + dds_strretcode(rc));
      const auto* x = reinterpret_cast<const DDS_XTypes_TypeObject*>(obj);
      TypePtr t;
      try {
        if (x->_d != DDS_XTypes_EK_COMPLETE) throw std::runtime_error("peer returned a minimal type object only");
        t = from_object(x->_u.complete);
      } catch (...) {
        dds_free_typeobj(obj);
        throw;
      }
      dds_free_typeobj(obj);
      cache_[key] = t;
      return t;
    }
    default:
      throw std::runtime_error("type identifier kind " + std::to_string(id._d) + " (wide strings, maps, minimal ids) is not supported");
  }
}

TypePtr TypeResolver::from_object(const DDS_XTypes_CompleteTypeObject& o) {
  switch (o._d) {
    case DDS_XTypes_TK_STRUCTURE: {
      const auto& s = o._u.struct_type;
      auto t = std::make_shared<Type>();
      t->kind = Kind::Struct;
      t->name = s.header.detail.type_name;
      t->extensibility = (s.struct_flags & DDS_XTypes_IS_MUTABLE)      ? Extensibility::Mutable
                         : (s.struct_flags & DDS_XTypes_IS_APPENDABLE) ? Extensibility::Appendable
                                                                       : Extensibility::Final;
      if (s.header.base_type._d != DDS_XTypes_TK_NONE) t->members = from_id(s.header.base_type)->members;
      for (std::uint32_t i = 0; i < s.member_seq._length; ++i) {
        const auto& m = s.member_seq._buffer[i];
        Member mm;
        mm.name = m.detail.name;
        mm.id = m.common.member_id;
        mm.key = (m.common.member_flags & DDS_XTypes_IS_KEY) != 0;
        mm.optional = (m.common.member_flags & DDS_XTypes_IS_OPTIONAL) != 0;
        mm.type = from_id(m.common.member_type_id);
        t->members.push_back(std::move(mm));
      }
      return t;
    }
    case DDS_XTypes_TK_ENUM: {
      const auto& e = o._u.enumerated_type;
      auto t = std::make_shared<Type>();
      t->kind = Kind::Enum;
      t->name = e.header.detail.type_name;
      t->bit_bound = e.header.common.bit_bound;
      for (std::uint32_t i = 0; i < e.literal_seq._length; ++i)
        t->enumerators.emplace_back(e.literal_seq._buffer[i].detail.name, e.literal_seq._buffer[i].common.value);
      return t;
    }
    case DDS_XTypes_TK_ALIAS: return from_id(o._u.alias_type.body.common.related_type);
    case DDS_XTypes_TK_SEQUENCE:
      return sequence_of(from_id(o._u.sequence_type.element.common.type), o._u.sequence_type.header.common.bound);
    case DDS_XTypes_TK_ARRAY: {
      const auto& b = o._u.array_type.header.common.bound_seq;
      return array_of(from_id(o._u.array_type.element.common.type), std::vector<std::uint32_t>(b._buffer, b._buffer + b._length));
    }
    default: throw std::runtime_error("type kind " + std::to_string(o._d) + " (unions, bitmasks, maps) is not supported by pivot tap");
  }
}

}  // namespace pivot::tap
