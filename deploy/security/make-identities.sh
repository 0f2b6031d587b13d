#!/usr/bin/env bash
# Makes everything DDS-Security needs for one CoMuRoS system (docs/security.md):
#   ca/identity_ca.{key,cert}.pem      signs the participants' identity certificates
#   ca/permissions_ca.{key,cert}.pem   signs governance and permissions documents
#   governance.p7s                     protected discovery, encrypted comuros topics
#   <identity>/{key,cert}.pem          one identity per service, robot agent and driver
#   <identity>/permissions.p7s         what that identity may publish and subscribe
# Idempotent: existing keys and certificates are kept (so running systems keep
# trusting each other); the XML documents are rewritten and re-signed each run.
#
# usage: make-identities.sh OUT_DIR [--scenario scenario.json] [--domain N] [--partition PATTERN]
#   --scenario   robots come from its "robots" object (default: scenarios/hardware_experiment)
#   --domain     DDS domain the permissions allow (default: 0-232, any)
#   --partition  partition pattern the permissions allow (default: *)
set -euo pipefail

die() { echo "make-identities.sh: $*" >&2; exit 2; }

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
out=""
scenario="$here/../../scenarios/hardware_experiment/scenario.json"
domain=""
partition="*"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --scenario) [[ $# -ge 2 ]] || die "--scenario needs a file"; scenario="$2"; shift 2 ;;
    --domain) [[ $# -ge 2 ]] || die "--domain needs a number"; domain="$2"; shift 2 ;;
    --partition) [[ $# -ge 2 ]] || die "--partition needs a pattern"; partition="$2"; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) [[ -z "$out" ]] || die "one output directory only (got '$out' and '$1')"; out="$1"; shift ;;
  esac
done
[[ -n "$out" ]] || die "missing OUT_DIR (usage: make-identities.sh OUT_DIR [--scenario FILE] [--domain N] [--partition P])"
[[ -f "$scenario" ]] || die "scenario file '$scenario' not found (pass --scenario path/to/scenario.json)"
if [[ -n "$domain" ]]; then
  [[ "$domain" =~ ^[0-9]+$ && "$domain" -le 232 ]] || die "--domain '$domain' is not a DDS domain id 0..232"
fi
case "$partition" in *[\<\>\&\"]*) die "--partition '$partition' must not contain XML characters <>&\"" ;; esac
command -v openssl >/dev/null || die "openssl not found (apt-get install openssl)"
command -v python3 >/dev/null || die "python3 not found (it reads the robot names from the scenario)"

robots="$(python3 - "$scenario" <<'PY'
import json, re, sys
path = sys.argv[1]
try:
    robots = json.load(open(path)).get("robots")
except (OSError, ValueError) as e:
    sys.exit(f"{path}: not valid JSON ({e})")
if not isinstance(robots, dict) or not robots:
    sys.exit(f"{path}: 'robots' must be a non-empty object of robot name -> spec")
for name in robots:
    if not re.fullmatch(r"[A-Za-z0-9_-]+", name):
        sys.exit(f"{path}: robot name '{name}' must be letters, digits, '_' or '-' (it becomes a certificate subject)")
    print(name)
PY
)" || die "cannot read robot names from '$scenario'"

mkdir -p "$out/ca"
out="$(cd "$out" && pwd)"
umask 077  # private keys are readable by their owner only

# Subject names are what permissions grants and the task manager's robot
# check (docs/security.md) match on: keep them in one place.
subject() { echo "/O=CoMuRoS/CN=$1"; }
subject_xml() { echo "CN=$1,O=CoMuRoS"; }

make_ca() {  # name, CN
  local key="$out/ca/$1.key.pem" cert="$out/ca/$1.cert.pem"
  [[ -s "$key" ]] || openssl ecparam -name prime256v1 -genkey -noout -out "$key" 2>/dev/null
  [[ -s "$cert" ]] || openssl req -x509 -new -key "$key" -sha256 -days 3650 -subj "/O=CoMuRoS/CN=$2" -out "$cert"
}
make_ca identity_ca "CoMuRoS Identity CA"
make_ca permissions_ca "CoMuRoS Permissions CA"

sign() {  # xml in, p7s out: S/MIME signed by the permissions CA, as Fast DDS requires
  openssl smime -sign -in "$1" -text -out "$2" -signer "$out/ca/permissions_ca.cert.pem" \
    -inkey "$out/ca/permissions_ca.key.pem"
}

domain_xml() {
  if [[ -n "$domain" ]]; then echo "<id>$domain</id>"; else echo "<id_range><min>0</min><max>232</max></id_range>"; fi
}

# Governance: unauthenticated participants are refused, discovery and
# liveliness are protected, every comuros topic is encrypted and access-controlled.
cat > "$out/governance.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>$(domain_xml)</domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>comuros/*</topic_expression>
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
XML
sign "$out/governance.xml" "$out/governance.p7s"

# Grants: identity name, then "pub:" and "sub:" topic lists (topics.h). A
# topic not listed is denied (default DENY).
topics_xml() {
  local t
  for t in $1; do echo "              <topic>comuros/$t</topic>"; done
}
rule() {  # publish|subscribe, topics
  [[ -n "$2" ]] || return 0
  cat <<XML
          <$1>
            <topics>
$(topics_xml "$2")
            </topics>
            <partitions><partition>$partition</partition></partitions>
          </$1>
XML
}

make_identity() {  # name, publish topics, subscribe topics
  local name="$1" dir="$out/$1"
  mkdir -p "$dir"
  [[ -s "$dir/key.pem" ]] || openssl ecparam -name prime256v1 -genkey -noout -out "$dir/key.pem" 2>/dev/null
  if [[ ! -s "$dir/cert.pem" ]]; then
    openssl req -new -key "$dir/key.pem" -subj "$(subject "$name")" -out "$dir/cert.csr"
    openssl x509 -req -in "$dir/cert.csr" -CA "$out/ca/identity_ca.cert.pem" -CAkey "$out/ca/identity_ca.key.pem" \
      -CAcreateserial -CAserial "$out/ca/identity_ca.srl" -sha256 -days 3650 -out "$dir/cert.pem" 2>/dev/null
    rm -f "$dir/cert.csr"
  fi
  cat > "$dir/permissions.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>$(subject_xml "$name")</subject_name>
      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2099-12-31T23:59:59</not_after></validity>
      <allow_rule>
        <domains>$(domain_xml)</domains>
$(rule publish "$2")
$(rule subscribe "$3")
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  sign "$dir/permissions.xml" "$dir/permissions.p7s"
  # Every identity checks signatures against the same CAs: link them in so a
  # directory per identity is self-contained (copy it to that robot's host).
  cp "$out/ca/identity_ca.cert.pem" "$dir/identity_ca.cert.pem"
  cp "$out/ca/permissions_ca.cert.pem" "$dir/permissions_ca.cert.pem"
  cp "$out/governance.p7s" "$dir/governance.p7s"
}

# Who talks on what: the topics each executable's sources use (topics.h).
# Request/reply pairs: the requester publishes .../request and subscribes
# .../reply, the replier the opposite. Every service announces itself on
# comuros/services.
make_identity task-manager \
  "chat chat/history/reply plan task_assignment llm/request services" \
  "chat chat/history/request user_command robot_state task_status event/classified llm/reply services"
make_identity llm-gateway "llm/reply services" "llm/request services"
make_identity event-classifier "event/classified chat llm/request services" "event/raw plan llm/reply services"
make_identity world-sim "world/state world/reply services" "world/command services"
make_identity chat "chat user_command event/raw chat/history/request services" \
  "chat chat/history/reply plan robot_state world/state services"
# The CLI (comuros demo/say/event/up and the tests' observers) watches everything it reports.
make_identity cli "chat user_command event/raw chat/history/request services" \
  "chat chat/history/reply plan robot_state task_status task_assignment event/classified driver/*/goal driver/*/result driver/*/cancel driver/*/state world/state services"
while read -r robot; do
  [[ -n "$robot" ]] || continue
  # The driver topics are the robot's own (comuros/driver/R/...): agent.R and
  # driver.R may use R's only. On shared topics permissions cannot say which
  # robot a sample is about: the task manager accepts robot_state and
  # task_status for robot R only from the identity agent.R (docs/security.md,
  # "One robot cannot speak for another").
  d="driver/$robot"
  make_identity "agent.$robot" \
    "robot_state task_status $d/goal $d/cancel $d/agent chat llm/request services" \
    "task_assignment $d/feedback $d/result $d/state llm/reply services"
  # A driver also plays its part in a formation (formation/state), asks the
  # gateway's vision route (llm/request) and watches its agent ($d/agent: it
  # stops its goal when the agent has gone silent).
  make_identity "driver.$robot" \
    "$d/feedback $d/result $d/state event/raw world/command formation/state llm/request services" \
    "$d/goal $d/cancel $d/agent world/state world/reply formation/state llm/reply services"
done <<< "$robots"

echo "$out: identities for task-manager llm-gateway event-classifier world-sim chat cli and agent/driver of:" $robots
