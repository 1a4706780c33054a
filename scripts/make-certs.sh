#!/usr/bin/env bash
# DDS Security material for a pursuit run (docs/security.md), made with openssl: an identity CA, a
# permissions CA, a certificate and key per agent, for the world and for a viewer, the governance document
# and the permissions, both signed by the permissions CA as S/MIME (.p7s). The folder is what
# `--secure DIR` of `pursuit world|agent|launch|view` reads.
#
# usage: scripts/make-certs.sh --out DIR [--agents IDS] [--domains MIN-MAX] [--days N] [--expired NAME]...
#   --agents   agent ids, comma-separated, ranges allowed (default 0-9,100,101: scenarios/paper.yaml)
#   --domains  the DDS domains the documents allow (default 0-230, the highest id Cyclone DDS 0.10 parses in them)
#   --days     validity of every certificate (default 365)
#   --expired  make NAME's certificate (world, view or agent-ID) one that expired in 2020 (for tests)
#
# DIR/identity_ca.pem, DIR/permissions_ca.pem   the two CAs (their keys in DIR/private/: keep them apart)
# DIR/governance.xml, DIR/governance.p7s        authenticated discovery, encrypted data, no unauthenticated peer
# DIR/NAME/cert.pem, DIR/NAME/key.pem           NAME = world, view, agent-ID
# DIR/NAME/permissions.xml, .p7s                NAME's grant: which topics it may publish and read
set -euo pipefail

out="" agents="0-9,100,101" domains="0-230" days=365 expired=()
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --agents) agents="$2"; shift 2 ;;
    --domains) domains="$2"; shift 2 ;;
    --days) days="$2"; shift 2 ;;
    --expired) expired+=("$2"); shift 2 ;;
    -h|--help) sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "make-certs.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[ -n "$out" ] || { echo "make-certs.sh: --out DIR is required (see --help)" >&2; exit 2; }
command -v openssl > /dev/null || { echo "make-certs.sh: openssl is not installed (apt-get install openssl)" >&2; exit 2; }
[[ "$domains" =~ ^([0-9]+)-([0-9]+)$ ]] || { echo "make-certs.sh: --domains '$domains': expected MIN-MAX" >&2; exit 2; }
dmin="${BASH_REMATCH[1]}" dmax="${BASH_REMATCH[2]}"
[[ "$days" =~ ^[1-9][0-9]*$ ]] || { echo "make-certs.sh: --days '$days': expected a positive number" >&2; exit 2; }

ids=()
IFS=',' read -ra items <<< "$agents"
for item in "${items[@]}"; do
  if [[ "$item" =~ ^([0-9]+)-([0-9]+)$ ]]; then
    for ((i = BASH_REMATCH[1]; i <= BASH_REMATCH[2]; i++)); do ids+=("$i"); done
  elif [[ "$item" =~ ^[0-9]+$ ]]; then
    ids+=("$item")
  else
    echo "make-certs.sh: --agents '$agents': '$item' is not an id or a range A-B" >&2; exit 2
  fi
done
names=(world view)
for i in "${ids[@]}"; do names+=("agent-$i"); done
for e in "${expired[@]}"; do
  [[ " ${names[*]} " == *" $e "* ]] || { echo "make-certs.sh: --expired '$e': no such identity (${names[*]})" >&2; exit 2; }
done

mkdir -p "$out/private"
chmod 700 "$out/private"
ca_db="$out/private/ca"
rm -rf "$ca_db"
mkdir -p "$ca_db/new"
: > "$ca_db/index.txt"
echo 1000 > "$ca_db/serial"
cat > "$ca_db/openssl.cnf" <<CNF
[ ca ]
default_ca = identity_ca
[ identity_ca ]
database = $ca_db/index.txt
serial = $ca_db/serial
new_certs_dir = $ca_db/new
certificate = $out/identity_ca.pem
private_key = $out/private/identity_ca.key
default_md = sha256
policy = any
unique_subject = no
copy_extensions = none
x509_extensions = participant
[ any ]
countryName = optional
organizationName = optional
commonName = supplied
[ participant ]
basicConstraints = CA:false
keyUsage = digitalSignature, keyAgreement
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid
[ ca_cert ]
basicConstraints = critical, CA:true
keyUsage = critical, keyCertSign, cRLSign, digitalSignature
subjectKeyIdentifier = hash
CNF

key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2> /dev/null; chmod 600 "$1"; }

# The two CAs, self-signed (an identity CA signs the participants, a permissions CA the documents).
for ca in identity permissions; do
  key "$out/private/${ca}_ca.key"
  openssl req -x509 -new -key "$out/private/${ca}_ca.key" -subj "/C=NL/O=pursuit/CN=pursuit $ca CA" -days "$days" \
    -config "$ca_db/openssl.cnf" -extensions ca_cert -out "$out/${ca}_ca.pem" 2> /dev/null
done

subject() { echo "CN=$1,O=pursuit,C=NL"; }  # RFC 2253 order (most specific first) of /C=NL/O=pursuit/CN=NAME
for n in "${names[@]}"; do
  mkdir -p "$out/$n"
  key "$out/$n/key.pem"
  openssl req -new -key "$out/$n/key.pem" -subj "/C=NL/O=pursuit/CN=$n" -out "$ca_db/$n.csr" 2> /dev/null
  if [[ " ${expired[*]} " == *" $n "* ]]; then
    validity=(-startdate 20200101000000Z -enddate 20200201000000Z)
  else
    validity=(-days "$days")
  fi
  openssl ca -batch -notext -config "$ca_db/openssl.cnf" "${validity[@]}" -in "$ca_db/$n.csr" -out "$out/$n/cert.pem" 2> "$ca_db/$n.log" ||
    { echo "make-certs.sh: openssl ca failed for $n:" >&2; cat "$ca_db/$n.log" >&2; exit 1; }
done

domain_set="<domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>"
# Governance: only authenticated participants take part; discovery, liveliness and every pursuit topic's
# data are encrypted; reading and writing a pursuit topic need a grant in the permissions.
cat > "$out/governance.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $domain_set
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>pursuit/*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>false</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>NONE</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML

not_before="$(date -u +%Y-%m-%dT%H:%M:%S -d '-1 day')"
not_after="$(date -u +%Y-%m-%dT%H:%M:%S -d "+$days days")"
# grant NAME PUBLISH-TOPICS SUBSCRIBE-TOPICS: allowed in the domains, everything else denied.
grant() {
  local topics
  echo "    <grant name=\"$1\">"
  echo "      <subject_name>$(subject "$1")</subject_name>"
  echo "      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>"
  echo "      <allow_rule>"
  echo "        $domain_set"
  for kind in publish subscribe; do
    [ "$kind" = publish ] && topics="$2" || topics="$3"
    [ -n "$topics" ] || continue
    echo "        <$kind><topics>"
    for t in $topics; do echo "          <topic>$t</topic>"; done
    echo "        </topics></$kind>"
  done
  echo "      </allow_rule>"
  echo "      <default>DENY</default>"
  echo "    </grant>"
}
# permissions NAME PUBLISH SUBSCRIBE: DIR/NAME/permissions.xml and .p7s, the grant of that identity alone (a
# participant sends its permissions in every handshake: one grant keeps them small).
permissions() {
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"'
    echo '     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">'
    echo '  <permissions>'
    grant "$@"
    echo '  </permissions>'
    echo '</dds>'
  } > "$out/$1/permissions.xml"
  sign "$out/$1/permissions"
}
sign() {
  openssl smime -sign -text -in "$1.xml" -out "$1.p7s" -signer "$out/permissions_ca.pem" \
    -inkey "$out/private/permissions_ca.key" 2> /dev/null
}
sign "$out/governance"
agent_topics="pursuit/agent/intent pursuit/agent/status pursuit/coalition/advert pursuit/coalition/proposal pursuit/coalition/commit"
# The world alone publishes the map and the states; it reads what the agents write, and the map topic (a map
# it reads is another world's: reported, docs/reliability.md).
permissions world "pursuit/world/map pursuit/world/state" "$agent_topics pursuit/world/map"
# A viewer (`view`, `record`) publishes nothing and reads every topic: its panel shows the world's topics and
# the adverts and commits (each pursuer's Ω, the agreement's TSD, rounds and latency), and its Foxglove
# channels and recordings carry all seven.
permissions view "" "pursuit/world/map pursuit/world/state $agent_topics"
# Agents publish the agent and coalition topics (never the world's) and read the others' (not the intents).
for i in "${ids[@]}"; do
  permissions "agent-$i" "$agent_topics" \
    "pursuit/world/map pursuit/world/state pursuit/agent/status pursuit/coalition/advert pursuit/coalition/proposal pursuit/coalition/commit"
done
echo "make-certs.sh: ${#names[@]} identities (${names[*]}) in $out"
