#!/usr/bin/python3
"""pivot keys: the DDS Security keystore (docs/security.md).

  init [--dir DIR] [--topics FILE] [--days N] [--sign] [--force]
      two CAs (identities, permissions), one identity per entry of the topic graph
      (deploy/launch/topics.yaml), the signed governance document and one signed permissions
      document per identity, derived from the topic graph alone.
  list [--dir DIR]                        identities, their grants and expiry
  add NAME --publish T.. --subscribe T..  one more identity (a hardware driver, a new stage)
  check NAME.. [--dir DIR]                why an identity would be refused, before DDS says so
  revoke NAME [--dir DIR]                 delete an identity (rotate: revoke, then add)

Private keys are written mode 0600 into DIR (default run/keys, ignored by git); nothing here
is ever committed. Uses the openssl command line (Debian's openssl)."""
import argparse
import datetime
import os
import re
import secrets
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEFAULT_DIR = os.path.join(ROOT, "run", "keys")
DEFAULT_TOPICS = os.path.join(ROOT, "deploy", "launch", "topics.yaml")
ORG, COUNTRY = "Pivot", "NL"
DOMAINS = (0, 230)  # the ids Cyclone 0.10 accepts in a governance or permissions document
NAME_RE = re.compile(r"^[A-Za-z][A-Za-z0-9_-]{0,31}$")
TOPIC_RE = re.compile(r"^(\*|[A-Za-z][A-Za-z0-9_]{0,63})$")


class KeystoreError(Exception):
    pass


def openssl(*args, stdin=None):
    r = subprocess.run(["openssl", *args], input=stdin, capture_output=True, text=True)
    if r.returncode != 0:
        raise KeystoreError(f"openssl {args[0]} failed: {r.stderr.strip()}")
    return r.stdout


def subject_dn(name):
    """The certificate subject, and the same name as the permissions document writes it
    (RFC 4514 order, most specific first: the form Cyclone compares)."""
    return f"/C={COUNTRY}/O={ORG}/CN={name}", f"CN={name},O={ORG},C={COUNTRY}"


def write_private(path, text):
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    with os.fdopen(fd, "w") as f:
        f.write(text)


def new_key(path):
    key = openssl("genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:prime256v1")
    write_private(path, key)


def make_ca(d, kind, days):
    key, cert = os.path.join(d, f"{kind}_ca.key"), os.path.join(d, f"{kind}_ca.pem")
    new_key(key)
    openssl("req", "-x509", "-new", "-key", key, "-out", cert, "-days", str(days), "-sha256",
            "-subj", f"/C={COUNTRY}/O={ORG}/CN=Pivot {kind} CA")


def make_identity_cert(d, ident_dir, name, days):
    key, cert = os.path.join(ident_dir, "key.pem"), os.path.join(ident_dir, "cert.pem")
    new_key(key)
    subj, _ = subject_dn(name)
    with tempfile.NamedTemporaryFile("w", suffix=".csr", delete=False) as csr:
        csr_path = csr.name
    try:
        openssl("req", "-new", "-key", key, "-out", csr_path, "-subj", subj)
        openssl("x509", "-req", "-in", csr_path, "-CA", os.path.join(d, "ca", "identity_ca.pem"),
                "-CAkey", os.path.join(d, "ca", "identity_ca.key"), "-set_serial", str(secrets.randbits(63)),
                "-out", cert, "-days", str(days), "-sha256")
    finally:
        os.unlink(csr_path)


def sign(d, xml_path):
    openssl("smime", "-sign", "-text", "-in", xml_path, "-out", xml_path[:-4] + ".p7s",
            "-signer", os.path.join(d, "ca", "permissions_ca.pem"), "-inkey", os.path.join(d, "ca", "permissions_ca.key"))


def domains_xml(indent):
    return f"{indent}<domains><id_range><min>{DOMAINS[0]}</min><max>{DOMAINS[1]}</max></id_range></domains>\n"


def governance_xml(protection):
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
{domains_xml("      ")}      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>{protection}</metadata_protection_kind>
          <data_protection_kind>{protection}</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
"""


def permissions_xml(name, publish, subscribe, not_before, not_after):
    _, dn = subject_dn(name)

    def rule(tag, topics):
        if not topics:
            return ""
        items = "".join(f"<topic>{t}</topic>" for t in topics)
        return f"        <{tag}><topics>{items}</topics></{tag}>\n"

    return f"""<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="{name}">
      <subject_name>{dn}</subject_name>
      <validity><not_before>{not_before:%Y-%m-%dT%H:%M:%S}</not_before><not_after>{not_after:%Y-%m-%dT%H:%M:%S}</not_after></validity>
      <allow_rule>
{domains_xml("        ")}{rule("publish", publish)}{rule("subscribe", subscribe)}      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
"""


def load_topics(path):
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except OSError as e:
        raise KeystoreError(f"{path}: cannot read: {e.strerror}")
    except yaml.YAMLError as e:
        raise KeystoreError(f"{path}: YAML error: {e}")
    if not isinstance(doc, dict) or set(doc) != {"identities"} or not isinstance(doc["identities"], dict):
        raise KeystoreError(f"{path}: needs exactly one key, 'identities', a map of name -> publish/subscribe")
    out = {}
    for name, g in doc["identities"].items():
        check_name(name, path)
        if not isinstance(g, dict) or set(g) - {"publish", "subscribe"}:
            raise KeystoreError(f"{path}: identities.{name}: only 'publish' and 'subscribe' lists are allowed")
        pub, sub = g.get("publish") or [], g.get("subscribe") or []
        for t in [*pub, *sub]:
            check_topic(t, f"{path}: identities.{name}")
        out[name] = (list(pub), list(sub))
    return out


def check_name(name, where):
    if not isinstance(name, str) or not NAME_RE.match(name):
        raise KeystoreError(f"{where}: identity name {name!r} must be a letter then up to 31 letters, digits, '-' or '_'")


def check_topic(t, where):
    if not isinstance(t, str) or not TOPIC_RE.match(t):
        raise KeystoreError(f"{where}: topic {t!r} is not a topic name or '*'")


def create_identity(d, name, publish, subscribe, days, permissions_days=None):
    ident = os.path.join(d, "identities", name)
    os.makedirs(ident, mode=0o700, exist_ok=True)
    make_identity_cert(d, ident, name, days)
    now = datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0, tzinfo=None)
    not_after = now + datetime.timedelta(days=days if permissions_days is None else permissions_days)
    not_before = min(now - datetime.timedelta(minutes=5), not_after - datetime.timedelta(days=1))
    xml = os.path.join(ident, "permissions.xml")
    with open(xml, "w") as f:
        f.write(permissions_xml(name, publish, subscribe, not_before, not_after))
    sign(d, xml)


def cmd_init(a):
    d = os.path.abspath(a.dir)
    if os.path.exists(os.path.join(d, "ca")) and not a.force:
        raise KeystoreError(f"{d} already holds a keystore (--force replaces it, and every identity in it)")
    graph = load_topics(a.topics)
    if a.force and os.path.isdir(d):
        shutil.rmtree(d)
    os.makedirs(os.path.join(d, "ca"), mode=0o700, exist_ok=True)
    os.chmod(d, 0o700)
    make_ca(os.path.join(d, "ca"), "identity", a.days * 5)
    make_ca(os.path.join(d, "ca"), "permissions", a.days * 5)
    gov = os.path.join(d, "governance.xml")
    with open(gov, "w") as f:
        f.write(governance_xml("SIGN" if a.sign else "ENCRYPT"))
    sign(d, gov)
    for name, (pub, sub) in graph.items():
        create_identity(d, name, pub, sub, a.days)
        print(f"identity {name}: publish {', '.join(pub) or '-'}; subscribe {', '.join(sub) or '-'}")
    print(f"keystore {d}: {len(graph)} identities, topic data {'SIGN' if a.sign else 'ENCRYPT'}, valid {a.days} days")


def read_grant(d, name):
    path = os.path.join(d, "identities", name, "permissions.xml")
    root = ET.parse(path).getroot()
    g = root.find("permissions/grant")
    topics = lambda tag: [t.text for t in g.findall(f"allow_rule/{tag}/topics/topic")]
    return {"subject": g.findtext("subject_name"), "not_after": g.findtext("validity/not_after"),
            "publish": topics("publish"), "subscribe": topics("subscribe")}


def cert_end(path):
    return openssl("x509", "-in", path, "-noout", "-enddate").strip().split("=", 1)[1]


def identities(d):
    base = os.path.join(d, "identities")
    if not os.path.isdir(base):
        raise KeystoreError(f"{d}: no keystore (deploy/pivot keys init)")
    return sorted(os.listdir(base))


def cmd_list(a):
    d = os.path.abspath(a.dir)
    print(f"keystore {d}")
    print(f"{'identity':<12} {'certificate until':<26} {'permissions until':<20} grants")
    for name in identities(d):
        g = read_grant(d, name)
        print(f"{name:<12} {cert_end(os.path.join(d, 'identities', name, 'cert.pem')):<26} {g['not_after']:<20} "
              f"publish {', '.join(g['publish']) or '-'}; subscribe {', '.join(g['subscribe']) or '-'}")


def cmd_add(a):
    d = os.path.abspath(a.dir)
    check_name(a.name, "add")
    for t in [*a.publish, *a.subscribe]:
        check_topic(t, "add")
    if not os.path.isdir(os.path.join(d, "ca")):
        raise KeystoreError(f"{d}: no keystore (deploy/pivot keys init)")
    if os.path.exists(os.path.join(d, "identities", a.name)):
        raise KeystoreError(f"identity {a.name} exists (revoke it first to make a new one)")
    create_identity(d, a.name, a.publish, a.subscribe, a.days, a.permissions_days)
    print(f"identity {a.name}: publish {', '.join(a.publish) or '-'}; subscribe {', '.join(a.subscribe) or '-'}")


def cmd_revoke(a):
    d = os.path.abspath(a.dir)
    path = os.path.join(d, "identities", a.name)
    if not os.path.isdir(path):
        raise KeystoreError(f"no identity {a.name} in {d}")
    shutil.rmtree(path)
    print(f"identity {a.name} deleted; running participants keep it until they restart")


def problems(d, name):
    """What DDS Security would refuse about this identity, in words."""
    ident = os.path.join(d, "identities", name)
    ca = os.path.join(d, "ca")
    out = []
    if not os.path.isdir(ident):
        return [f"no identity '{name}' in {d} (deploy/pivot keys list)"]
    for f in ("key.pem", "cert.pem", "permissions.p7s"):
        if not os.path.exists(os.path.join(ident, f)):
            out.append(f"{f} missing")
    if out:
        return out
    r = subprocess.run(["openssl", "verify", "-CAfile", os.path.join(ca, "identity_ca.pem"), os.path.join(ident, "cert.pem")],
                       capture_output=True, text=True)
    if r.returncode != 0:
        m = re.search(r"error \d+ at \d+ depth lookup: (.*)", r.stdout + r.stderr)
        out.append("certificate not signed by this keystore's identity CA, or expired (openssl: " +
                   (m.group(1) if m else (r.stdout + r.stderr).strip().splitlines()[-1]) + ")")
    for label, p7s in (("permissions", os.path.join(ident, "permissions.p7s")), ("governance", os.path.join(d, "governance.p7s"))):
        r = subprocess.run(["openssl", "smime", "-verify", "-in", p7s, "-CAfile", os.path.join(ca, "permissions_ca.pem"), "-text"],
                           capture_output=True, text=True)
        if r.returncode != 0:
            out.append(f"{label} document: signature does not verify against the permissions CA "
                       f"(altered after signing, or signed by another CA)")
            continue
        if label == "permissions":
            try:
                root = ET.fromstring(r.stdout[r.stdout.find("<"):])
            except ET.ParseError as e:
                out.append(f"permissions document does not parse: {e}")
                continue
            g = root.find("permissions/grant")
            now = datetime.datetime.now(datetime.timezone.utc).replace(tzinfo=None)
            nb = datetime.datetime.fromisoformat(g.findtext("validity/not_before"))
            na = datetime.datetime.fromisoformat(g.findtext("validity/not_after"))
            if now > na:
                out.append(f"permissions expired at {na:%Y-%m-%d %H:%M:%S} UTC")
            if now < nb:
                out.append(f"permissions not valid before {nb:%Y-%m-%d %H:%M:%S} UTC")
            _, dn = subject_dn(name)
            if g.findtext("subject_name") != dn:
                out.append(f"permissions are for '{g.findtext('subject_name')}', the certificate is '{dn}'")
            # An identity of the topic graph must hold the grants the graph gives it now (a
            # keystore made before a topic was added refuses that reader or writer at run time).
            try:
                graph = load_topics(DEFAULT_TOPICS)
            except KeystoreError:
                graph = {}
            if name in graph:
                topics = lambda tag: {t.text for t in g.findall(f"allow_rule/{tag}/topics/topic")}
                for tag, want in (("publish", graph[name][0]), ("subscribe", graph[name][1])):
                    missing = sorted(set(want) - topics(tag))
                    if missing:
                        out.append(f"permissions lack {tag} {', '.join(missing)} that deploy/launch/topics.yaml grants "
                                   f"(a keystore from an older topic graph: deploy/pivot keys init --force)")
    return out


def cmd_check(a):
    d = os.path.abspath(a.dir)
    bad = 0
    for name in a.names:
        p = problems(d, name)
        if p:
            bad += 1
            for line in p:
                print(f"identity {name}: {line}", file=sys.stderr)
        elif not a.quiet:
            print(f"identity {name}: ok")
    return 1 if bad else 0


def main(argv):
    ap = argparse.ArgumentParser(prog="pivot keys", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)

    def with_dir(p):
        p.add_argument("--dir", default=os.environ.get("PIVOT_KEYS", DEFAULT_DIR), help="keystore (default run/keys or $PIVOT_KEYS)")
        return p

    p = with_dir(sub.add_parser("init"))
    p.add_argument("--topics", default=DEFAULT_TOPICS)
    p.add_argument("--days", type=int, default=365, help="validity of identities and permissions (CAs: 5x)")
    p.add_argument("--sign", action="store_true", help="topic data signed instead of encrypted")
    p.add_argument("--force", action="store_true")
    with_dir(sub.add_parser("list"))
    p = with_dir(sub.add_parser("add"))
    p.add_argument("name")
    p.add_argument("--publish", nargs="*", default=[])
    p.add_argument("--subscribe", nargs="*", default=[])
    p.add_argument("--days", type=int, default=365)
    p.add_argument("--permissions-days", type=float, default=None,
                   help="permissions validity if not --days (negative: already expired, for tests)")
    p = with_dir(sub.add_parser("check"))
    p.add_argument("names", nargs="+")
    p.add_argument("--quiet", action="store_true")
    p = with_dir(sub.add_parser("revoke"))
    p.add_argument("name")
    a = ap.parse_args(argv)
    try:
        return {"init": cmd_init, "list": cmd_list, "add": cmd_add, "check": cmd_check, "revoke": cmd_revoke}[a.cmd](a) or 0
    except KeystoreError as e:
        print(f"pivot keys: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
