"""Test PKI for DDS Security, made fresh in each test's temp dir (no key is ever committed):
an ECDSA P-256 CA, certificates signed by it, and the governance and permissions documents
signed by the CA with `openssl smime -sign -text` (DDS Security 1.1 builtin plugins).

The governance encrypts discovery, liveliness, and every topic's submessages and payloads, but
not the RTPS message as a whole (rtps_protection_kind NONE): with ENCRYPT there, Debian's Fast DDS
2.9.1 aborted the fusion in add_statistics_submessage (assertion on the message size; a message
filled to its maximum has no room left once encrypted, which later upstream versions account
for). Discovery protection still hides the topic names, data protection the samples."""
import os
import subprocess

from harness import TestFailure

SUBJECT_FIELDS = "/C=DE/O=jointflow/CN={cn}"


def _openssl(*args, cwd):
    r = subprocess.run(["openssl", *args], cwd=cwd, capture_output=True, text=True, timeout=60)
    if r.returncode != 0:
        raise TestFailure(f"openssl {' '.join(args)}: {r.stderr.strip()}")
    return r.stdout


def make_ca(d, name):
    _openssl("ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", f"{name}.key", cwd=d)
    _openssl("req", "-new", "-x509", "-key", f"{name}.key", "-out", f"{name}.pem", "-days", "30",
             "-subj", SUBJECT_FIELDS.format(cn=name), cwd=d)
    return os.path.join(d, f"{name}.pem"), os.path.join(d, f"{name}.key")


def make_identity(d, name, ca):
    """A certificate for `name` signed by `ca` (pem, key); returns (cert, key, RFC 2253 subject)."""
    ca_pem, ca_key = ca
    _openssl("ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", f"{name}.key", cwd=d)
    _openssl("req", "-new", "-key", f"{name}.key", "-out", f"{name}.csr", "-subj", SUBJECT_FIELDS.format(cn=name), cwd=d)
    _openssl("x509", "-req", "-in", f"{name}.csr", "-CA", ca_pem, "-CAkey", ca_key, "-CAcreateserial",
             "-out", f"{name}.pem", "-days", "30", cwd=d)
    # The permissions' <subject_name> must equal this exactly (FASTDDS-NOTES.md).
    subject = _openssl("x509", "-in", f"{name}.pem", "-noout", "-subject", "-nameopt", "RFC2253", cwd=d)
    subject = subject.strip().removeprefix("subject=").strip()
    return os.path.join(d, f"{name}.pem"), os.path.join(d, f"{name}.key"), subject


GOVERNANCE = """<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <domain_access_rules>
    <domain_rule>
      <domains><id>{domain}</id></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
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
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
"""

GRANT = """    <grant name="{name}">
      <subject_name>{subject}</subject_name>
      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2100-01-01T00:00:00</not_after></validity>
      <allow_rule>
        <domains><id>{domain}</id></domains>
        <publish><topics><topic>*</topic></topics></publish>
        <subscribe><topics><topic>*</topic></topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
"""


def sign(d, xml_name, text, ca):
    ca_pem, ca_key = ca
    with open(os.path.join(d, xml_name), "w") as f:
        f.write(text)
    out = xml_name.replace(".xml", ".p7s")
    _openssl("smime", "-sign", "-in", xml_name, "-text", "-out", out, "-signer", ca_pem, "-inkey", ca_key, cwd=d)
    return os.path.join(d, out)


def make_deployment(d, domain, ca_name, identities):
    """A CA, one certificate per identity, governance and permissions granting all of them.
    Returns {identity: security block for the config}."""
    os.makedirs(d, exist_ok=True)
    ca = make_ca(d, ca_name)
    ids = {n: make_identity(d, n, ca) for n in identities}
    gov = sign(d, "governance.xml", GOVERNANCE.format(domain=domain), ca)
    grants = "".join(GRANT.format(name=n, subject=s, domain=domain) for n, (_, _, s) in ids.items())
    perm = sign(d, "permissions.xml", f'<?xml version="1.0" encoding="UTF-8"?>\n<dds>\n  <permissions>\n{grants}'
                                      "  </permissions>\n</dds>\n", ca)
    return {n: (f'security {{ identity_ca: "{ca[0]}" identity_certificate: "{c}" private_key: "{k}" '
                f'governance: "{gov}" permissions: "{perm}" log_file: "{os.path.join(d, n + "-{process}-security.log")}" }}')
            for n, (c, k, _) in ids.items()}
