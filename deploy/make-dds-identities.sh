#!/usr/bin/env bash
# Makes the DDS Security material of deploy/cyclonedds/secure.xml with openssl:
#   a CA (identity CA and permissions CA in one: one organisation, one trust anchor),
#   the identities vehicle, ground and observer (EC P-256 keys, certificates signed by the CA),
#   governance.p7s and permissions.p7s (deploy/cyclonedds/*.xml, S/MIME-signed by the CA).
# usage: deploy/make-dds-identities.sh OUT_DIR [DAYS]    (DAYS of validity, default 365)
# Re-running keeps an existing CA and identities and re-signs the documents, so a fleet keeps its
# trust anchor; delete OUT_DIR to start over. Keep ca_key.pem off the vehicle: it is what makes
# identities. docs/security.md says how to make your own for a real vehicle and ground.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
out="${1:?usage: make-dds-identities.sh OUT_DIR [DAYS]}"
days="${2:-365}"
case "$days" in '' | *[!0-9]*) echo "make-dds-identities: DAYS must be a positive integer, got '$days'" >&2; exit 2 ;; esac
mkdir -p "$out"
chmod 700 "$out"
cd "$out"
umask 077
export OPENSSL_CONF=/dev/null  # no site openssl.cnf surprises

new_key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2>/dev/null; }

if [ ! -s ca_cert.pem ] || [ ! -s ca_key.pem ]; then
  new_key ca_key.pem
  openssl req -x509 -new -key ca_key.pem -sha256 -days "$days" \
    -subj "/C=NL/O=tunnelfly/CN=tunnelfly CA" -out ca_cert.pem
fi

for role in vehicle ground observer; do
  [ -s "${role}_cert.pem" ] && [ -s "${role}_key.pem" ] && continue
  new_key "${role}_key.pem"
  openssl req -new -key "${role}_key.pem" -subj "/C=NL/O=tunnelfly/CN=tunnelfly ${role}" \
    -out "${role}.csr"
  openssl x509 -req -in "${role}.csr" -CA ca_cert.pem -CAkey ca_key.pem -CAcreateserial \
    -days "$days" -sha256 -out "${role}_cert.pem" 2>/dev/null
  rm -f "${role}.csr"
done

subject() { openssl x509 -in "$1_cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//'; }
not_before=$(date -u +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+${days} days" +%Y-%m-%dT%H:%M:%S)
sed -e "s|@VEHICLE_SUBJECT@|$(subject vehicle)|" -e "s|@GROUND_SUBJECT@|$(subject ground)|" \
  -e "s|@OBSERVER_SUBJECT@|$(subject observer)|" \
  -e "s|@NOT_BEFORE@|${not_before}|g" -e "s|@NOT_AFTER@|${not_after}|g" \
  "$here/cyclonedds/permissions.xml.in" > permissions.xml
cp "$here/cyclonedds/governance.xml" governance.xml
for doc in governance permissions; do
  openssl smime -sign -in "$doc.xml" -text -out "$doc.p7s" -signer ca_cert.pem -inkey ca_key.pem
done
chmod 644 ca_cert.pem ./*_cert.pem governance.p7s permissions.p7s
echo "make-dds-identities: CA, vehicle, ground, observer and signed documents in $out"
