#!/usr/bin/python3
"""pivot keys: the DDS Security keystore (docs/security.md).

  init [--dir DIR] [--ca-dir DIR] [--topics FILE] [--days N] [--sign] [--force]
      two CAs (identities, permissions), one identity per entry of the topic graph
      (deploy/launch/topics.yaml), the signed governance document and one signed permissions
      document per identity, derived from the topic graph alone, and an empty revocation list.
  list [--dir DIR]                        identities, their grants and expiry
  add NAME --publish T.. --subscribe T..  one more identity (a hardware driver, a new stage)
  check NAME.. [--dir DIR]                why an identity would be refused, before DDS says so
  xml NAME [--dir DIR]                    the <Security> section of Cyclone's XML for the identity: any
                                          Cyclone program (ddsperf, your own) joins the secured stack with it
  revoke NAME [--dir DIR] [--ca-dir DIR]  put its certificate on the revocation list (crl.pem,
                                          which every participant loads) and delete it; rotate:
                                          revoke, then add (a new key, serial and permissions)

The CAs' private keys live apart from the keystore the services read: in --ca-dir (default
DIR + "-ca", e.g. run/keys-ca), needed only to init, add and revoke. The keystore holds the CA
certificates, the CRL, and per identity its key, certificate (X.509 v3, a random serial) and
signed permissions. --key-password-file FILE (init, add) encrypts the identities' private
keys (AES-256) with the password in FILE; services read it from $PIVOT_KEY_PASSWORD_FILE.
Private keys are written mode 0600 into 0700 folders (default under run/, ignored by git);
nothing here is ever committed. Uses the openssl command line (Debian's openssl)."""
import argparse
import glob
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
# A grant entry: a topic (or "*", or a prefix and "*": "DDSPerf*"), optionally "@partition" (a
# partition name, or "*").
TOPIC_RE = re.compile(r"^(\*|[A-Za-z][A-Za-z0-9_]{0,63}\*?)(@(\*|[A-Za-z][A-Za-z0-9_-]{0,63}))?$")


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


def new_key(path, password_file=None):
    enc = ["-aes256", "-pass", f"file:{password_file}"] if password_file else []
    key = openssl("genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:prime256v1", *enc)
    write_private(path, key)


def ca_dir_of(a):
    """Where the CAs' private keys are: --ca-dir, else the keystore's folder + "-ca"."""
    return os.path.abspath(a.ca_dir) if getattr(a, "ca_dir", None) else os.path.abspath(a.dir).rstrip("/") + "-ca"


def random_serial():
    return "0x" + secrets.token_hex(16)  # 128 bits: a rotated identity never repeats a serial


def make_ca(ca, d, kind, days):
    """The CA's key and certificate in `ca`; the certificate also in the keystore `d`/ca."""
    key, cert = os.path.join(ca, f"{kind}_ca.key"), os.path.join(ca, f"{kind}_ca.pem")
    new_key(key)
    usage = "keyCertSign,cRLSign" + (",digitalSignature" if kind == "permissions" else "")  # it signs the documents
    openssl("req", "-x509", "-new", "-key", key, "-out", cert, "-days", str(days), "-sha256", "-set_serial", random_serial(),
            "-subj", f"/C={COUNTRY}/O={ORG}/CN=Pivot {kind} CA", "-addext", "basicConstraints=critical,CA:TRUE,pathlen:0",
            "-addext", f"keyUsage=critical,{usage}", "-addext", "subjectKeyIdentifier=hash")
    shutil.copyfile(cert, os.path.join(d, "ca", f"{kind}_ca.pem"))


def need_ca(ca):
    for f in ("identity_ca.key", "permissions_ca.key"):
        if not os.path.exists(os.path.join(ca, f)):
            raise KeystoreError(f"the CA keys are not in {ca} (--ca-dir names their folder; keys init made it)")


def make_identity_cert(ca, ident_dir, name, days, password_file=None):
    key, cert = os.path.join(ident_dir, "key.pem"), os.path.join(ident_dir, "cert.pem")
    new_key(key, password_file)
    subj, _ = subject_dn(name)
    with tempfile.TemporaryDirectory() as t:
        csr, ext = os.path.join(t, "req.csr"), os.path.join(t, "v3.ext")
        with open(ext, "w") as f:
            f.write("basicConstraints=critical,CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n"
                    "subjectKeyIdentifier=hash\nauthorityKeyIdentifier=keyid\n")
        passin = ["-passin", f"file:{password_file}"] if password_file else []
        openssl("req", "-new", "-key", key, "-out", csr, "-subj", subj, *passin)
        openssl("x509", "-req", "-in", csr, "-CA", os.path.join(ca, "identity_ca.pem"), "-CAkey", os.path.join(ca, "identity_ca.key"),
                "-set_serial", random_serial(), "-out", cert, "-days", str(days), "-sha256", "-extfile", ext)


def ca_config(ca, days):
    """openssl ca's configuration for the identity CA's revocation list."""
    path = os.path.join(ca, "crl.cnf")
    index = os.path.join(ca, "index.txt")
    if not os.path.exists(index):
        open(index, "w").close()
        with open(index + ".attr", "w") as f:
            f.write("unique_subject = no\n")
    if not os.path.exists(os.path.join(ca, "crlnumber")):
        with open(os.path.join(ca, "crlnumber"), "w") as f:
            f.write("01\n")
    with open(path, "w") as f:
        f.write(f"""[ ca ]
default_ca = pivot_identity_ca
[ pivot_identity_ca ]
database = {index}
crlnumber = {os.path.join(ca, "crlnumber")}
certificate = {os.path.join(ca, "identity_ca.pem")}
private_key = {os.path.join(ca, "identity_ca.key")}
default_md = sha256
default_crl_days = {days}
""")
    return path


def write_crl(ca, d, days=3650):
    """The identity CA's current revocation list, into the keystore (ca/crl.pem)."""
    conf = ca_config(ca, days)
    openssl("ca", "-config", conf, "-gencrl", "-out", os.path.join(ca, "crl.pem"))
    shutil.copyfile(os.path.join(ca, "crl.pem"), os.path.join(d, "ca", "crl.pem"))


def sign(ca, xml_path):
    openssl("smime", "-sign", "-text", "-in", xml_path, "-out", xml_path[:-4] + ".p7s",
            "-signer", os.path.join(ca, "permissions_ca.pem"), "-inkey", os.path.join(ca, "permissions_ca.key"))


def domains_xml(indent):
    return f"{indent}<domains><id_range><min>{DOMAINS[0]}</min><max>{DOMAINS[1]}</max></id_range></domains>\n"


# The command and state topics: their submessages carry a MAC per receiving participant
# (metadata ..._WITH_ORIGIN_AUTHENTICATION), so a reader holding the topic's data key (tap,
# monitor, bridge) still cannot forge a sample another reader would accept.
ORIGIN_TOPICS = ("JointCommand", "SensorState*", "RobotState*", "GaitReference*", "SimControl", "GaitParametersCommand", "EStop")


def governance_xml(protection, origin_authentication=True):
    def rule(expression, metadata):
        return f"""        <topic_rule>
          <topic_expression>{expression}</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>{metadata}</metadata_protection_kind>
          <data_protection_kind>{protection}</data_protection_kind>
        </topic_rule>
"""
    origin = "".join(rule(t, protection + "_WITH_ORIGIN_AUTHENTICATION") for t in ORIGIN_TOPICS) if origin_authentication else ""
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
{origin}{rule("*", protection)}      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
"""


def split_entry(entry, tag):
    """A grant entry "Topic" or "Topic@partition" as (topic, partition). A bare publish entry is
    the default partition; a bare subscribe entry every partition (reading is granted by topic;
    partitions bind a writer's authority: pivot/dds/authority.hpp)."""
    topic, _, partition = entry.partition("@")
    if not _:
        partition = "" if tag == "publish" else "*"
    return topic, partition


def permissions_xml(name, publish, subscribe, not_before, not_after):
    _, dn = subject_dn(name)

    def rule(tag, entries):
        by_partition = {}
        for e in entries:
            topic, partition = split_entry(e, tag)
            by_partition.setdefault(partition, []).append(topic)
        out = ""
        for partition, topics in by_partition.items():
            items = "".join(f"<topic>{t}</topic>" for t in topics)
            parts = f"<partitions><partition>{partition}</partition></partitions>" if partition else ""
            out += f"        <{tag}><topics>{items}</topics>{parts}</{tag}>\n"
        return out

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
        raise KeystoreError(f"{where}: {t!r} is not a topic name or '*', optionally with '@partition'")


def create_identity(d, ca, name, publish, subscribe, days, permissions_days=None, password_file=None):
    ident = os.path.join(d, "identities", name)
    os.makedirs(ident, mode=0o700, exist_ok=True)
    make_identity_cert(ca, ident, name, days, password_file)
    now = datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0, tzinfo=None)
    not_after = now + datetime.timedelta(days=days if permissions_days is None else permissions_days)
    not_before = min(now - datetime.timedelta(minutes=5), not_after - datetime.timedelta(days=1))
    xml = os.path.join(ident, "permissions.xml")
    with open(xml, "w") as f:
        f.write(permissions_xml(name, publish, subscribe, not_before, not_after))
    sign(ca, xml)


def cmd_init(a):
    d, ca = os.path.abspath(a.dir), ca_dir_of(a)
    if os.path.exists(os.path.join(d, "ca")) and not a.force:
        raise KeystoreError(f"{d} already holds a keystore (--force replaces it, and every identity in it)")
    if ca == d or ca.startswith(d.rstrip("/") + "/"):
        raise KeystoreError(f"--ca-dir {ca} is inside the keystore {d}: the CA keys must live apart from it")
    graph = load_topics(a.topics)
    if a.force:
        for folder in (d, ca):
            if os.path.isdir(folder):
                shutil.rmtree(folder)
    os.makedirs(os.path.join(d, "ca"), mode=0o700, exist_ok=True)
    os.makedirs(ca, mode=0o700, exist_ok=True)
    os.chmod(d, 0o700)
    os.chmod(ca, 0o700)
    make_ca(ca, d, "identity", a.days * 5)
    make_ca(ca, d, "permissions", a.days * 5)
    write_crl(ca, d, a.days * 5)
    gov = os.path.join(d, "governance.xml")
    with open(gov, "w") as f:
        f.write(governance_xml("SIGN" if a.sign else "ENCRYPT", not a.no_origin_auth))
    sign(ca, gov)
    for name, (pub, sub) in graph.items():
        create_identity(d, ca, name, pub, sub, a.days, password_file=a.key_password_file)
        print(f"identity {name}: publish {', '.join(pub) or '-'}; subscribe {', '.join(sub) or '-'}")
    print(f"keystore {d}: {len(graph)} identities, topic data {'SIGN' if a.sign else 'ENCRYPT'}"
          f"{'' if a.no_origin_auth else ', command and state topics with origin authentication'}, valid {a.days} days; "
          f"CA keys in {ca}{'; private keys encrypted' if a.key_password_file else ''}")


def read_grant(d, name):
    path = os.path.join(d, "identities", name, "permissions.xml")
    root = ET.parse(path).getroot()
    g = root.find("permissions/grant")
    return {"subject": g.findtext("subject_name"), "not_after": g.findtext("validity/not_after"),
            "publish": granted(g, "publish"), "subscribe": granted(g, "subscribe")}


def granted(g, tag):
    """A grant's entries of `tag` as topics.yaml writes them ("Topic", "Topic@partition")."""
    out = []
    for crit in g.findall(f"allow_rule/{tag}"):
        parts = [p.text or "" for p in crit.findall("partitions/partition")] or [""]
        for t in crit.findall("topics/topic"):
            for p in parts:
                out.append(t.text if (p == "" and tag == "publish") or (p == "*" and tag == "subscribe") else f"{t.text}@{p}")
    return out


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
    ca = ca_dir_of(a)
    need_ca(ca)
    create_identity(d, ca, a.name, a.publish, a.subscribe, a.days, a.permissions_days, a.key_password_file)
    print(f"identity {a.name}: publish {', '.join(a.publish) or '-'}; subscribe {', '.join(a.subscribe) or '-'}")


def cmd_revoke(a):
    d, ca = os.path.abspath(a.dir), ca_dir_of(a)
    path = os.path.join(d, "identities", a.name)
    if not os.path.isdir(path):
        raise KeystoreError(f"no identity {a.name} in {d}")
    need_ca(ca)
    serial = openssl("x509", "-in", os.path.join(path, "cert.pem"), "-noout", "-serial").strip().split("=", 1)[1]
    openssl("ca", "-config", ca_config(ca, 3650), "-revoke", os.path.join(path, "cert.pem"))
    write_crl(ca, d)
    shutil.rmtree(path)
    print(f"identity {a.name} revoked (certificate serial {serial} on {os.path.join(d, 'ca', 'crl.pem')}) and deleted; "
          f"every participant refuses it from its next start (running ones loaded the list when they started)")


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
    crl = os.path.join(ca, "crl.pem")
    with_crl = ["-crl_check", "-CRLfile", crl] if os.path.exists(crl) else []
    r = subprocess.run(["openssl", "verify", *with_crl, "-CAfile", os.path.join(ca, "identity_ca.pem"), os.path.join(ident, "cert.pem")],
                       capture_output=True, text=True)
    if r.returncode != 0 and "revoked" in (r.stdout + r.stderr):
        return [f"certificate revoked (on {crl}: deploy/pivot keys revoke)"]
    for leftover in ("identity_ca.key", "permissions_ca.key"):
        if os.path.exists(os.path.join(ca, leftover)):
            out.append(f"a CA private key ({leftover}) is inside the keystore {d}: any process that reads the keystore can mint "
                       f"identities (deploy/pivot keys init --force makes a keystore with the CA keys apart)")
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
                for tag, want in (("publish", graph[name][0]), ("subscribe", graph[name][1])):
                    missing = sorted(set(want) - set(granted(g, tag)))
                    if missing:
                        out.append(f"permissions lack {tag} {', '.join(missing)} that deploy/launch/topics.yaml grants "
                                   f"(a keystore from an older topic graph: deploy/pivot keys init --force)")
    return out


def plugin_dir():
    """Where Debian's Cyclone DDS keeps its security plugins."""
    for pattern in ("/usr/lib/*/libddsc0debian/libdds_security_auth.so", "/usr/lib/*/libdds_security_auth.so",
                    "/usr/lib/libdds_security_auth.so"):
        found = sorted(glob.glob(pattern))
        if found:
            return os.path.dirname(found[0])
    raise KeystoreError("Cyclone DDS's security plugins (libdds_security_auth.so) are not installed")


def security_xml(d, name):
    """The <Domain><Security> section of Cyclone's XML config for identity `name`: what any
    Cyclone program (ddsperf, a program built against idl/) needs to join the secured stack."""
    ident, ca, lib = os.path.join(d, "identities", name), os.path.join(d, "ca"), plugin_dir()
    if not os.path.isdir(ident):
        raise KeystoreError(f"no identity '{name}' in {d} (keys list)")
    pw = os.environ.get("PIVOT_KEY_PASSWORD_FILE")
    password = f"<Password>{open(pw).readline().strip()}</Password>" if pw else ""

    def library(kind, init, fini):
        return f'<Library path="{lib}/libdds_security_{kind}.so" initFunction="{init}" finalizeFunction="{fini}"/>'
    return ("<Domain><Security>"
            f"<Authentication>{library('auth', 'init_authentication', 'finalize_authentication')}"
            f"<IdentityCA>file:{ca}/identity_ca.pem</IdentityCA><IdentityCertificate>file:{ident}/cert.pem</IdentityCertificate>"
            f"<PrivateKey>file:{ident}/key.pem</PrivateKey>{password}<CRL>file:{ca}/crl.pem</CRL></Authentication>"
            f"<AccessControl>{library('ac', 'init_access_control', 'finalize_access_control')}"
            f"<PermissionsCA>file:{ca}/permissions_ca.pem</PermissionsCA><Governance>file:{d}/governance.p7s</Governance>"
            f"<Permissions>file:{ident}/permissions.p7s</Permissions></AccessControl>"
            f"<Cryptographic>{library('crypto', 'init_crypto', 'finalize_crypto')}</Cryptographic>"
            "</Security></Domain>")


def cmd_xml(a):
    print(security_xml(os.path.abspath(a.dir), a.name))
    return 0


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
    p.add_argument("--no-origin-auth", action="store_true",
                   help="no origin authentication on the command and state topics (to measure its cost)")
    p.add_argument("--force", action="store_true")
    p.add_argument("--ca-dir", default=None, help="the CAs' private keys (default: the keystore's folder + '-ca')")
    p.add_argument("--key-password-file", default=None, help="encrypt the identities' private keys with the password in FILE")
    with_dir(sub.add_parser("list"))
    p = with_dir(sub.add_parser("add"))
    p.add_argument("name")
    p.add_argument("--publish", nargs="*", default=[])
    p.add_argument("--subscribe", nargs="*", default=[])
    p.add_argument("--days", type=int, default=365)
    p.add_argument("--permissions-days", type=float, default=None,
                   help="permissions validity if not --days (negative: already expired, for tests)")
    p.add_argument("--ca-dir", default=None, help="the CAs' private keys (default: the keystore's folder + '-ca')")
    p.add_argument("--key-password-file", default=None, help="encrypt the private key with the password in FILE")
    p = with_dir(sub.add_parser("check"))
    p.add_argument("names", nargs="+")
    p.add_argument("--quiet", action="store_true")
    p = with_dir(sub.add_parser("xml"))
    p.add_argument("name")
    p = with_dir(sub.add_parser("revoke"))
    p.add_argument("name")
    p.add_argument("--ca-dir", default=None, help="the CAs' private keys (default: the keystore's folder + '-ca')")
    a = ap.parse_args(argv)
    try:
        return {"init": cmd_init, "list": cmd_list, "add": cmd_add, "check": cmd_check, "xml": cmd_xml, "revoke": cmd_revoke}[a.cmd](a) or 0
    except KeystoreError as e:
        print(f"pivot keys: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
