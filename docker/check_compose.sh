#!/usr/bin/env bash
# Validates docker/compose.yaml without a Docker engine (Debian docker-compose 1.29):
# the file parses, and the services and profiles are the documented ones.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
compose=(docker-compose -f "$here/compose.yaml")
command -v docker-compose >/dev/null || { echo "check_compose: docker-compose not installed"; exit 1; }
"${compose[@]}" config -q
services="$("${compose[@]}" config --services | sort | tr '\n' ' ')"
expected="dashboard hw_bridge keystore learner planner recorder sim "
[ "$services" = "$expected" ] || { echo "check_compose: services '$services', expected '$expected'"; exit 1; }
out="$("${compose[@]}" config)"
# hw_bridge and dashboard are opt-in profiles; the four default services have none.
/usr/bin/python3 - "$out" "$here/.." <<'PY'
import os, sys, yaml
doc = yaml.safe_load(sys.argv[1])
repo = sys.argv[2]
s = doc["services"]
assert s["hw_bridge"]["profiles"] == ["hardware"], s["hw_bridge"].get("profiles")
assert s["dashboard"]["profiles"] == ["dashboard"], s["dashboard"].get("profiles")
for name in ("sim", "planner", "learner", "recorder"):
    assert "profiles" not in s[name], name
    assert s[name]["network_mode"] == "host", name
    env = s[name]["environment"]
    assert "ROS_DOMAIN_ID" in env and "PRONK_LOCALHOST_ONLY" in env, name
assert s["recorder"]["command"][0] == "record"
# DDS-Security: every DDS service has its enclave and the keystore read-only; loopback-only and
# unsecured by default except the hardware bridge (secured, Enforce); keystore is opt-in.
enclaves = {"sim": "/pronk/sim", "planner": "/pronk/planner", "learner": "/pronk/learner",
            "recorder": "/pronk/monitor", "dashboard": "/pronk/monitor", "hw_bridge": "/pronk/hw_bridge"}
for name, enclave in enclaves.items():
    env = s[name]["environment"]
    assert env["ROS_SECURITY_ENCLAVE_OVERRIDE"] == enclave, name
    assert env["ROS_SECURITY_STRATEGY"] == "Enforce" and env["ROS_SECURITY_KEYSTORE"] == "/keystore", name
    assert any(v.endswith(":/keystore:ro") for v in s[name]["volumes"]), name
    secure_default = "true" if name == "hw_bridge" else "false"
    if "PRONK_SECURE" not in os.environ:
        assert env["ROS_SECURITY_ENABLE"] == secure_default, (name, env["ROS_SECURITY_ENABLE"])
    if name != "hw_bridge" and "PRONK_LOCALHOST_ONLY" not in os.environ:
        assert env["PRONK_LOCALHOST_ONLY"] == "1", name
        assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST", name
assert s["keystore"]["profiles"] == ["secure"]
assert s["keystore"]["command"][:2] == ["security", "generate-artifacts"]
assert any(v.endswith(":/keystore:rw") for v in s["keystore"]["volumes"])
assert s["hw_bridge"]["network_mode"] == "host"
for name in ("sim", "planner", "learner", "recorder", "hw_bridge"):
    assert s[name]["build"]["dockerfile"] == "docker/Dockerfile", name
# Files the commands name inside the images (/src/<component>/... = the repository's files the
# Dockerfile copies into the runtime stage) must exist.
for name, svc in s.items():
    for arg in list(svc.get("command") or []) + list(svc.get("entrypoint") or []):
        if isinstance(arg, str) and arg.startswith("/src/"):
            assert os.path.exists(os.path.join(repo, arg[len("/src/"):])), f"{name}: {arg} missing"
print("check_compose: ok,", len(s), "services")
PY
