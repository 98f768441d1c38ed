#!/usr/bin/env bash
# HARMONI developer entry point.
#   toolchain/dev.sh deps    install every Debian package the project needs (idempotent)
#   toolchain/dev.sh build   Release build into build/release (binaries in build/release/bin)
#   toolchain/dev.sh demo    deps + build + the main job
#   toolchain/dev.sh test    deps + every suite: native Release, ASan+UBSan, aarch64 under qemu,
#                            the cross-build determinism check, CAN tests in a guest kernel
#   toolchain/dev.sh test-extended
#                            the long runs kept out of `test`: every libFuzzer target for
#                            FUZZ_SECONDS (default 300) each, and the paper task in all three
#                            conditions over SEEDS (default 1..5), each must complete without a
#                            collision
#   toolchain/dev.sh bench   build and run every Google Benchmark suite (build/release/bin/bench_*)
#   toolchain/dev.sh golden  regenerate the committed determinism trace and hash
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
JOBS=${JOBS:-2}

# Debian packages, each with what it is for (the README lists them too).
PACKAGES=(
  build-essential cmake ninja-build pkg-config       # the native toolchain
  libeigen3-dev                                      # fixed-size linear algebra in the firmware
  libgtest-dev libgmock-dev                          # unit and property tests
  libbenchmark-dev                                   # Google Benchmark suites
  g++-aarch64-linux-gnu qemu-user                    # aarch64 cross build and running its tests
  liburdfdom-dev                                     # codegen reads the Panda URDF
  liborocos-kdl-dev                                  # kinematics oracle and benchmark peer
  libccd-dev                                         # convex collision (footprint, capsules)
  libmujoco-dev                                      # the simulated plant
  libsodium-dev                                      # host-link authentication (crypto_auth)
  libtomlplusplus-dev                                # toml++: robot, scenario, parameter files
  libboost-graph-dev                                 # Dijkstra benchmark peer
  libcli11-dev                                       # argument parsing (harmoni, harmoni-fw)
  nlohmann-json3-dev                                 # every --json output of harmoni
  libopencv-dev libopencv-contrib-dev                # vision: ArUco marker detection, the
                                                     # simulator's rendered camera (~190 packages;
                                                     # HARMONI_VISION=OFF builds without them)
  libjpeg62-turbo-dev                                # vision: MJPG camera frames to grey
  user-mode-linux can-utils iproute2 kmod            # a real kernel CAN stack for the CAN tests
  clang-format clang-tidy                            # style and lint checks
  clang libclang-rt-14-dev                           # libFuzzer targets (tests/fuzz)
  chromium                                           # renders `harmoni log report` in a test
)
ARM64_PACKAGES=(libgtest-dev:arm64 libc6-dev:arm64 libstdc++-12-dev:arm64
                libsodium-dev:arm64   # host-link MAC on the target
                libccd-dev:arm64      # footprint collision in firmware/nav
                libtomlplusplus-dev:arm64)  # TOML files (harmoni_hal is cross-built)

log() { printf '\n==> %s\n' "$*"; }

missing_packages() {
  local p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || echo "$p"
  done
}

cmd_deps() {
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  if ! dpkg --print-foreign-architectures | grep -qx arm64; then
    log "enabling the arm64 architecture for the cross build's libraries"
    $sudo dpkg --add-architecture arm64
  fi
  local missing
  missing=$(missing_packages "${PACKAGES[@]}" "${ARM64_PACKAGES[@]}")
  if [ -z "$missing" ]; then
    log "deps: all $(( ${#PACKAGES[@]} + ${#ARM64_PACKAGES[@]} )) packages already installed"
    return 0
  fi
  log "deps: installing" $missing
  $sudo apt-get update
  # shellcheck disable=SC2086
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends $missing
}

configure_build() {
  local preset=$1
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$JOBS"
}

cmd_build() {
  log "build: Release into build/release"
  configure_build release
}

run_ctest() {
  local preset=$1
  log "test: $preset"
  ctest --preset "$preset" -j "$JOBS"
}

check_format() {
  log "test: clang-format"
  local files
  files=$(git ls-files '*.cpp' '*.hpp' | grep -v '^generated/' || true)
  # shellcheck disable=SC2086
  clang-format --dry-run -Werror $files
}

check_tidy() {
  log "test: clang-tidy on firmware/ (checks in .clang-tidy)"
  local files out rc=0
  files=$(git ls-files 'firmware/*.cpp')
  # shellcheck disable=SC2086
  out=$(clang-tidy -p build/release --quiet --warnings-as-errors='*' $files 2>&1) || rc=$?
  grep -v "warnings generated" <<<"$out" || true
  return $rc
}

cross_hash_check() {
  log "test: aarch64 reproduces the native output hash"
  local trace=tests/data/synthetic_seed1.trace native cross
  native=$(build/release/bin/harmoni-fw --replay "$trace")
  cross=$(qemu-aarch64 -L /usr/aarch64-linux-gnu build/aarch64/bin/harmoni-fw --replay "$trace")
  echo "native:  $native"
  echo "aarch64: $cross"
  [ "$native" = "$cross" ] || { echo "aarch64 and native outputs differ"; return 1; }
  log "test: a recorded simulator run replays byte for byte, natively and on aarch64"
  build/release/bin/harmoni sim --quiet --log build/sim-run.hlog --trace build/sim-run.trace \
    >/dev/null
  build/release/bin/harmoni replay build/sim-run.trace --compare build/sim-run.hlog
  qemu-aarch64 -L /usr/aarch64-linux-gnu build/aarch64/bin/harmoni-fw --replay build/sim-run.trace \
    --log build/sim-run-aarch64.hlog
  cmp build/sim-run.hlog build/sim-run-aarch64.hlog && echo "aarch64 replay log identical"
}

cmd_test() {
  cmd_deps
  check_format
  configure_build release
  check_tidy
  run_ctest release
  configure_build asan
  run_ctest asan
  configure_build aarch64
  run_ctest aarch64
  cross_hash_check
  if [ -x tests/integration/can/run_in_uml.sh ]; then
    log "test: SocketCAN in a user-mode-linux guest"
    tests/integration/can/run_in_uml.sh
  fi
  log "all suites passed"
}

cmd_demo() {
  cmd_deps
  cmd_build
  log "demo: harmoni sim, the paper's task in simulation (scenario paper, haptic on)"
  build/release/bin/harmoni sim --log build/demo.hlog
  log "demo: the log it wrote"
  build/release/bin/harmoni log info build/demo.hlog
}

cmd_test_extended() {
  cmd_deps
  cmd_build
  local secs=${FUZZ_SECONDS:-300} f seed cond out fail=0
  # The log reader's corpus starts from a real log (the committed trace replayed), cut to 16 KiB,
  # so the fuzzer starts past the header and its CRCs.
  mkdir -p build/fuzz-corpus/fuzz_hunter_decode build/fuzz-corpus/fuzz_log_reader
  build/release/bin/harmoni replay tests/data/synthetic_seed1.trace --out build/fuzz-corpus/seed.hlog \
    >/dev/null
  head -c 16384 build/fuzz-corpus/seed.hlog >build/fuzz-corpus/fuzz_log_reader/seed.hlog
  # Every other target's seed, made by this build's own writers (tests/fuzz/fuzz_seeds.cpp).
  build/release/bin/harmoni-fuzz-seeds build/fuzz-corpus
  # FUZZ_JOBS targets at a time (default: one per core); each target's last status lines are
  # printed in order once all have run.
  local jobs=${FUZZ_JOBS:-$(nproc)} running=0 name findings
  log "test-extended: every fuzz target for ${secs} s, ${jobs} at a time"
  touch build/fuzz-corpus/.started  # findings of this run are the artifacts newer than this
  for f in build/release/bin/fuzz_*; do
    [ -x "$f" ] || continue
    name=$(basename "$f")
    mkdir -p "build/fuzz-corpus/$name"
    # -fork keeps going past a finding (each is written as crash-*/oom-*): the last status line
    # gives the executions per second, the coverage and the crash/oom counts.
    ( "$f" -max_total_time="$secs" -seed=1 -fork=1 -ignore_crashes=1 -ignore_ooms=1 \
        -artifact_prefix="build/fuzz-corpus/$name-" "build/fuzz-corpus/$name" 2>&1 |
        grep -E "^#[0-9]+:|ERROR|SUMMARY" | tail -n 4 >"build/fuzz-corpus/$name.summary" ) &
    running=$((running + 1))
    if [ "$running" -ge "$jobs" ]; then wait -n; running=$((running - 1)); fi
  done
  wait
  for f in build/release/bin/fuzz_*; do
    [ -x "$f" ] || continue
    log "test-extended: $f for ${secs} s"
    cat "build/fuzz-corpus/$(basename "$f").summary"
  done
  findings=$(find build/fuzz-corpus -maxdepth 1 -type f -newer build/fuzz-corpus/.started \
    \( -name 'fuzz_*-crash-*' -o -name 'fuzz_*-oom-*' -o -name 'fuzz_*-leak-*' \
    -o -name 'fuzz_*-timeout-*' \))
  if [ -n "$findings" ]; then
    echo "test-extended: the fuzzers found inputs that crash, leak, hang or exhaust memory:"
    echo "$findings"
    fail=1
  fi
  log "test-extended: the paper task, conditions x seeds ${SEEDS:-1 2 3 4 5}"
  printf '%-12s %4s  %-9s %8s %8s %10s %10s %6s %8s\n' condition seed completed nav_s manip_s \
    dev_x_m dev_y_m coll min_m
  for cond in haptic no-haptic distraction; do
    for seed in ${SEEDS:-1 2 3 4 5}; do
      out=$(build/release/bin/harmoni sim --quiet --json --condition "$cond" --seed "$seed") || true
      python3 - "$cond" "$seed" "$out" <<'PY' || fail=1
import json, sys
cond, seed, text = sys.argv[1], sys.argv[2], sys.argv[3]
try:
    s = json.loads(text)
except ValueError:
    print(f"{cond:12s} {seed:>4s}  no summary: {text!r}")
    sys.exit(1)
print(f"{cond:12s} {seed:>4s}  {str(s['completed']):9s} {s['nav_time_s']:8.1f} {s['manip_time_s']:8.1f} "
      f"{s['dev_mae_x_m']:10.4f} {s['dev_mae_y_m']:10.4f} {s['collisions']:6d} {s['min_obstacle_dist_m']:8.3f}")
sys.exit(0 if s["completed"] and s["collisions"] == 0 else 1)
PY
    done
  done
  [ "$fail" -eq 0 ] || {
    echo "test-extended: failed (a fuzz finding above, or a paper run that did not complete or collided)"
    return 1
  }
  log "test-extended passed"
}

cmd_bench() {
  cmd_build
  local b
  for b in build/release/bin/bench_*; do
    [ -x "$b" ] || continue
    log "bench: $b"
    "$b" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
  done
}

cmd_golden() {
  cmd_build
  build/release/bin/harmoni trace synth --frames 6000 --seed 1 -o tests/data/synthetic_seed1.trace
  build/release/bin/harmoni-fw --replay tests/data/synthetic_seed1.trace | awk '{print $4}' \
    > tests/golden/synthetic_seed1.hash
  echo "golden hash: $(cat tests/golden/synthetic_seed1.hash)"
}

case "${1:-}" in
  deps) cmd_deps ;;
  build) cmd_build ;;
  demo) cmd_demo ;;
  test) cmd_test ;;
  test-extended) cmd_test_extended ;;
  bench) cmd_bench ;;
  golden) cmd_golden ;;
  *) echo "usage: toolchain/dev.sh deps|build|demo|test|test-extended|bench|golden" >&2; exit 2 ;;
esac
