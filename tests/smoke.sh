#!/usr/bin/env bash
# Smoke test of a running gaitdecomp service: the README's curl examples against
# $GAITDECOMP_URL (default http://127.0.0.1:8080), checking the answers.
#   gaitdecomp serve --listen 127.0.0.1:8080 &   GAITDECOMP_URL=http://127.0.0.1:8080 tests/smoke.sh
# Optional: GAITDECOMP_API_KEY (sent as a bearer token).
set -euo pipefail
URL="${GAITDECOMP_URL:-http://127.0.0.1:8080}"
FIX="$(cd "$(dirname "$0")/.." && pwd)/fixtures/trials/default_swing"
AUTH=()
if [ -n "${GAITDECOMP_API_KEY:-}" ]; then AUTH=(-H "Authorization: Bearer ${GAITDECOMP_API_KEY}"); fi
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
check() { # name, python expression over d (the JSON answer) and s (the status)
  local name="$1" expr="$2" file="$3" status="$4"
  if python3 -c "import json,sys; s=$status; d=json.load(open('$file')); sys.exit(0 if ($expr) else 1)"; then
    pass=$((pass+1)); echo "ok   $name"
  else
    fail=$((fail+1)); echo "FAIL $name (status $status): $(head -c 400 "$file")"
  fi
}
req() { # name, method, path, [curl args...] -> writes $tmp/out.json, echoes status
  local method="$1" path="$2"; shift 2
  curl -sS -o "$tmp/out.json" -w '%{http_code}' -X "$method" "${AUTH[@]}" "$@" "$URL$path"
}

# Liveness, readiness, the spec
s=$(req GET /healthz);            check "GET /healthz" "s==200 and d['status']=='ok'" "$tmp/out.json" "$s"
s=$(req GET /readyz);             check "GET /readyz" "s==200 and d['status']=='ready'" "$tmp/out.json" "$s"
s=$(req GET /openapi.json);       cp "$tmp/out.json" "$tmp/spec.json"
check "GET /openapi.json" "s==200 and d['openapi']=='3.1.0'" "$tmp/spec.json" "$s"

# The models
s=$(req GET /v1/models);          check "GET /v1/models" "s==200 and any(m['id']=='gaitdecomp-default-23dof' for m in d['models'])" "$tmp/out.json" "$s"
s=$(req GET /v1/models/gaitdecomp-default-23dof)
check "GET /v1/models/{id}" "s==200 and len(d['coordinates'])==23 and len(d['muscles'])==42" "$tmp/out.json" "$s"

# The spec's examples are the README's request bodies
for ex in standing_positions standing_positions_from_q standing_accelerations inspect_pendulum; do
  python3 -c "import json; d=json.load(open('$tmp/spec.json')); json.dump(d['components']['examples']['$ex']['value'], open('$tmp/$ex.json','w'))"
done
s=$(req POST /v1/induced-positions -H 'Content-Type: application/json' --data-binary @"$tmp/standing_positions.json")
check "POST /v1/induced-positions (standing, built-in model)" "s==200 and d['computed_by']['model_id']=='gaitdecomp-default-23dof' and d['method']['n_frames']==3 and 'reconstruction_check' in d['joint_moment_decomposition']" "$tmp/out.json" "$s"
s=$(req POST /v1/induced-positions -H 'Content-Type: application/json' --data-binary @"$tmp/standing_positions_from_q.json")
check "POST /v1/induced-positions (coordinates only, filtered at 8 Hz)" "s==200 and 'cutoff 8 Hz' in d['processing']['kinematics']" "$tmp/out.json" "$s"
s=$(req POST /v1/induced-accelerations -H 'Content-Type: application/json' --data-binary @"$tmp/standing_accelerations.json")
check "POST /v1/induced-accelerations" "s==200 and d['variant']=='joint_moments' and d['frames'][0]['contact_active']=={'calcn_r': True, 'calcn_l': True}" "$tmp/out.json" "$s"
# The lab's files as multipart (the built-in model's swing fixture)
s=$(req POST /v1/induced-accelerations \
  -F 'options={"model_id": "gaitdecomp-default-23dof", "contact": {"model": "weld", "bodies": ["calcn_l"]}, "interval": {"from_s": 0.05, "to_s": 0.06}};type=application/json' \
  -F actuators=@"$FIX/swing_reserve_actuators.xml" -F kinematics=@"$FIX/swing_Kinematics_q.sto" \
  -F speeds=@"$FIX/swing_Kinematics_u.sto" -F accelerations=@"$FIX/swing_Kinematics_dudt.sto" \
  -F forces=@"$FIX/swing_Actuation_force.sto" -F external_loads=@"$FIX/swing_grf.xml" -F grf=@"$FIX/swing_grf.mot")
check "POST /v1/induced-accelerations (multipart files)" "s==200 and len(d['frames'])==11 and d['frames'][0]['contact_active']=={'calcn_l': True}" "$tmp/out.json" "$s"
s=$(req POST /v1/models/inspect -H 'Content-Type: application/json' --data-binary @"$tmp/inspect_pendulum.json")
check "POST /v1/models/inspect" "s==200 and d['coordinates'][0]['name']=='theta'" "$tmp/out.json" "$s"

# Errors are problems
s=$(req POST /v1/induced-positions -H 'Content-Type: application/json' --data-binary '{"model": {"id": "nope"}')
check "broken JSON -> 400 problem" "s==400 and d['type']=='urn:gaitdecomp:problem:invalid-json'" "$tmp/out.json" "$s"
python3 -c "import json; d=json.load(open('$tmp/standing_positions.json')); d['kinematics']['angle_unit']='deg'; json.dump(d, open('$tmp/bad_unit.json','w'))"
s=$(req POST /v1/induced-positions -H 'Content-Type: application/json' --data-binary @"$tmp/bad_unit.json")
check "degrees declared on radians -> 422 problem" "s==422 and d['pointer'].startswith('/kinematics/coordinates')" "$tmp/out.json" "$s"
s=$(req GET /v1/nothing)
check "unknown route -> 404 problem" "s==404 and d['type']=='urn:gaitdecomp:problem:not-found'" "$tmp/out.json" "$s"

# Metrics
code=$(curl -sS -o "$tmp/metrics.txt" -w '%{http_code}' "$URL/metrics")
if [ "$code" = 200 ] && grep -q '^gaitdecomp_requests_total{' "$tmp/metrics.txt" && grep -q '^gaitdecomp_queue_depth ' "$tmp/metrics.txt"; then
  pass=$((pass+1)); echo "ok   GET /metrics"
else
  fail=$((fail+1)); echo "FAIL GET /metrics"
fi
echo "smoke: $pass passed, $fail failed"
[ "$fail" = 0 ]
