#pragma once
// DDS Security for a participant (docs/security.md): the identity of this process comes from
// $PIVOT_IDENTITY (a name in the keystore) and $PIVOT_KEYS (the keystore `pivot keys init`
// made). Secure by default: without $PIVOT_IDENTITY a participant is refused, unless the
// process was told --insecure / $PIVOT_INSECURE=1 (then it warns at every start: any program
// on the domain may read every topic and command the robot).
#include <dds/dds.h>

#include <optional>
#include <string>

namespace pivot::dds {

struct SecurityIdentity {
  std::string keystore;  // absolute
  std::string name;
};

// The identity from the environment; throws std::runtime_error naming what is missing (an
// identity without a keystore, or a file of the keystore).
std::optional<SecurityIdentity> security_identity_from_env();
// The participant QoS properties that load Cyclone's authentication, access-control and
// cryptography plugins with this identity's certificate, key, governance and permissions.
void set_security_properties(dds_qos_t* qos, const SecurityIdentity& id);
// Whether this process may join unsecured ($PIVOT_INSECURE=1).
bool insecure_allowed();
// The error for a participant that would join `domain` without an identity.
std::string no_identity_error(int domain);
// The directory holding Cyclone's security plugins (found at build time).
const char* security_plugin_dir();

}  // namespace pivot::dds
