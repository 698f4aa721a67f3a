#!/usr/bin/env bash
# UAD on the CARLA leaderboard 1.0, Town05 Short or Long (docs/carla.md): a running CARLA server and
#   CARLA_ROOT, LEADERBOARD_ROOT, SCENARIO_RUNNER_ROOT set; ROUTES / SCENARIOS override the route and scenario files,
#   RESULTS the leaderboard's results JSON, PORT / TM_PORT the server and traffic-manager ports, PYTHON the interpreter.
# usage: scripts/carla_town05.sh <checkpoint, run dir or agent YAML> <short|long> [more leaderboard_evaluator.py flags]
set -euo pipefail
usage="usage: $0 <checkpoint, run dir or agent YAML> <short|long> [leaderboard_evaluator.py flags]"
config=${1:?$usage}
split=${2:?$usage}
shift 2
case $split in
  short | long) ;;
  *) echo "carla_town05.sh: the route set must be short or long, got '$split'" >&2; exit 2 ;;
esac
for var in CARLA_ROOT LEADERBOARD_ROOT SCENARIO_RUNNER_ROOT; do
  if [ -z "${!var:-}" ]; then
    echo "carla_town05.sh: $var is not set (the folder of your CARLA / leaderboard 1.0 / scenario_runner; docs/carla.md)" >&2
    exit 2
  fi
done
repo=$(cd "$(dirname "$0")/.." && pwd)
routes=${ROUTES:-$LEADERBOARD_ROOT/leaderboard/data/evaluation_routes/routes_town05_$split.xml}
scenarios=${SCENARIOS:-$LEADERBOARD_ROOT/leaderboard/data/scenarios/town05_all_scenarios.json}
for file in "$LEADERBOARD_ROOT/leaderboard/leaderboard_evaluator.py" "$routes" "$scenarios"; do
  if [ ! -f "$file" ]; then
    echo "carla_town05.sh: no file $file (set ROUTES / SCENARIOS to the Town05 $split route and scenario files)" >&2
    exit 2
  fi
done
results=${RESULTS:-$repo/logs/carla/town05_$split.json}
mkdir -p "$(dirname "$results")"
export PYTHONPATH="$CARLA_ROOT/PythonAPI/carla:$LEADERBOARD_ROOT:$SCENARIO_RUNNER_ROOT:$repo/src${PYTHONPATH:+:$PYTHONPATH}"
set -x
exec "${PYTHON:-python}" "$LEADERBOARD_ROOT/leaderboard/leaderboard_evaluator.py" \
  --routes="$routes" --scenarios="$scenarios" --track=SENSORS \
  --agent="$repo/src/uad/carla/uad_agent.py" --agent-config="$config" \
  --checkpoint="$results" --port="${PORT:-2000}" --trafficManagerPort="${TM_PORT:-8000}" "$@"
