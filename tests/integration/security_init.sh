#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# `fbsched security init` and the launcher's security: section (docs/security.md):
# the files it writes, that openssl verifies them, who may write what, that a
# re-run rotates the identities and keeps the CA, and the errors.
# usage: security_init.sh BIN_DIR SOURCE_DIR
set -u
bin=$(cd "$1" && pwd) src=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
ok() { echo "ok   $1"; }
bad() { echo "FAIL $1"; fail=1; }
expect() { if eval "$1"; then ok "$2"; else bad "$2"; fi; }

dep=$src/deploy/paper-mixed-secure.yaml
sec=$tmp/sec
out=$("$bin/fbsched" security init "$sec" "$dep" --monitor watcher:fastdds 2>&1)
expect '[ $? -eq 0 ]' "security init exits 0"
echo "$out" | sed 's/^/     /'
expect 'echo "$out" | grep -q "^created CA "' "a new CA is created"
for id in logger plant scheduler executor watcher; do
  d=$sec/identities/$id
  for f in identity_ca.pem permissions_ca.pem cert.pem key.pem governance.p7s permissions.xml permissions.p7s; do
    [ -f "$d/$f" ] || bad "$id: $f missing"
  done
  expect '[ "$(stat -c %a "$d/key.pem")" = 600 ]' "$id: its key is mode 600"
  expect 'openssl verify -CAfile "$sec/ca/ca_cert.pem" "$d/cert.pem" >/dev/null 2>&1' \
    "$id: openssl verifies its certificate against the CA"
  expect 'openssl smime -verify -text -in "$d/permissions.p7s" -CAfile "$d/permissions_ca.pem" 2>/dev/null | tr -d "\r" | cmp -s - "$d/permissions.xml"' \
    "$id: its permissions are signed by the CA (S/MIME) and equal permissions.xml"
  expect 'openssl smime -verify -text -in "$d/governance.p7s" -CAfile "$d/permissions_ca.pem" 2>/dev/null | tr -d "\r" | cmp -s - "$sec/governance.xml"' \
    "$id: the governance is signed by the CA"
  subject=$(openssl x509 -in "$d/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  expect 'grep -qF "<subject_name>$subject</subject_name>" "$d/permissions.xml"' \
    "$id: the grant names its certificate's subject ($subject)"
done
expect '[ "$(stat -c %a "$sec/ca/ca_key.pem")" = 600 ]' "the CA key is mode 600"

# Who may write what: only the scheduler commands, only the executor reports
# and run control (time_control), the monitor nothing.
writes() { sed -n '/<publish>/,/<\/publish>/p' "$sec/identities/$1/permissions.xml" | grep -c "<topic>$2</topic>"; }
expect '[ "$(writes scheduler fbsched/period_command)" = 1 ]' "the scheduler may write commands"
for id in logger plant executor watcher; do
  expect '[ "$(writes $id fbsched/period_command)" = 0 ]' "$id may not write commands"
done
for t in fbsched/utilisation_report fbsched/time_control; do
  expect '[ "$(writes executor $t)" = 1 ]' "the executor may write $t"
  for id in logger plant scheduler watcher; do
    expect '[ "$(writes $id $t)" = 0 ]' "$id may not write $t"
  done
done
expect '! grep -q "<publish>" "$sec/identities/watcher/permissions.xml"' "a monitor writes nothing"
expect 'grep -q "<allow_unauthenticated_participants>false<" "$sec/governance.xml" && grep -q "<data_protection_kind>ENCRYPT<" "$sec/governance.xml" && grep -q "<rtps_protection_kind>SIGN<" "$sec/governance.xml"' \
  "the governance refuses unauthenticated participants, encrypts the data and signs every message"

# Mixed vendors: every Cyclone subject hashes below every Fast DDS one (docs/security.md).
hash_byte() {
  # First byte of SHA-256 over the DER subject (after version, serial, signature, issuer, validity).
  /usr/bin/python3 - "$sec/identities/$1/cert.pem" <<'PY'
import hashlib, subprocess, sys
der = subprocess.run(["openssl", "x509", "-in", sys.argv[1], "-outform", "DER"], capture_output=True).stdout
def tlv(b, i):
    n = b[i + 1]; h = 2
    if n & 0x80:
        k = n & 0x7f; n = int.from_bytes(b[i + 2:i + 2 + k], "big"); h = 2 + k
    return i + h, n
i, _ = tlv(der, 0)          # Certificate
i, _ = tlv(der, i)          # TBSCertificate
fields = []
while len(fields) < 6:
    j, n = tlv(der, i); fields.append((i, j + n)); i = j + n
a, b = fields[5] if der[fields[0][0]] == 0xa0 else fields[4]
print(hashlib.sha256(der[a:b]).digest()[0])
PY
}
for id in logger scheduler; do
  expect '[ "$(hash_byte $id)" -lt 128 ]' "Cyclone identity $id: subject hash below 0x80 (it starts every handshake)"
done
for id in plant executor watcher; do
  expect '[ "$(hash_byte $id)" -ge 128 ]' "Fast DDS identity $id: subject hash at or above 0x80"
done

# Rotation: a re-run renews every identity and keeps the CA.
ca_before=$(sha256sum < "$sec/ca/ca_cert.pem")
cert_before=$(sha256sum < "$sec/identities/scheduler/cert.pem")
out=$("$bin/fbsched" security init "$sec" "$dep" 2>&1)
expect 'echo "$out" | grep -q "^reused CA "' "a re-run reuses the CA"
expect '[ "$ca_before" = "$(sha256sum < "$sec/ca/ca_cert.pem")" ]' "the CA is unchanged"
expect '[ "$cert_before" != "$(sha256sum < "$sec/identities/scheduler/cert.pem")" ]' "the scheduler's certificate is renewed"
expect '[ ! -e "$sec/identities/watcher" ] && echo "$out" | grep -q "removed identity watcher"' \
  "an identity no longer listed is removed"
"$bin/fbsched" security init "$sec" "$dep" --new-ca --quiet
expect '[ "$ca_before" != "$(sha256sum < "$sec/ca/ca_cert.pem")" ]' "--new-ca replaces the CA"

# The launcher: each process gets its identity; a missing one is an error before anything starts.
dry=$("$bin/fbsched-launch" "$dep" --security-dir "$sec" --dry-run 2>&1)
expect 'echo "$dry" | grep -q "DDS Security on (identities in $sec, from --security-dir)"' "--dry-run says security is on"
expect 'echo "$dry" | grep -q "FBSCHED_DDS_SECURITY=$sec/identities/scheduler "' "the scheduler runs on its identity"
err=$("$bin/fbsched-launch" "$dep" --security-dir "$tmp/none" --dry-run 2>&1)
rc=$?
expect '[ $rc -eq 2 ]' "a missing identity directory: exit 2 (got $rc)"
expect 'echo "$err" | grep -q -- "--security-dir: no identity for process .logger. in $tmp/none (create it with .fbsched security init"' \
  "the error names the option, the process and the fix: $err"
cd "$tmp" || exit 1
err=$("$bin/fbsched-launch" "$dep" --dry-run 2>&1)
expect 'echo "$err" | grep -q "paper-mixed-secure.yaml:[0-9]*: security.dir: no identity for process"' \
  "without --security-dir the error names the file, line and key: $err"
err=$("$bin/fbsched-launch" "$dep" --security-dir "$sec" --domain 231 --dry-run 2>&1)
expect 'echo "$err" | grep -q "with DDS Security on, use a domain in 0..230"' "domain 231 is refused with security on"
printf 'name: x\nsecurity: {path: a}\nprocesses: [{name: a, command: [true]}]\n' > bad.yaml
err=$("$bin/fbsched-launch" bad.yaml --dry-run 2>&1)
rc=$?
expect '[ $rc -eq 2 ] && echo "$err" | grep -q "bad.yaml:2:.*security.path"' "an unknown key under security: is an error naming it: $err"
err=$("$bin/fbsched" security init "$tmp/s2" "$tmp/missing.yaml" 2>&1)
rc=$?
expect '[ $rc -eq 2 ] && echo "$err" | grep -q "missing.yaml"' "security init of a missing deployment: exit 2 naming it: $err"
err=$("$bin/fbsched" security init "$tmp/s3" "$dep" --monitor w:rti 2>&1)
rc=$?
expect '[ $rc -eq 2 ] && echo "$err" | grep -q "unknown vendor .rti."' "an unknown monitor vendor: exit 2: $err"
exit $fail
