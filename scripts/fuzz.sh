#!/usr/bin/env bash
# Builds the libFuzzer targets of test/fuzz with clang 14 (coverage + ASan + UBSan, build-fuzz)
# and runs each for FUZZ_SECONDS (default 600) on a corpus seeded from the shipped files (maps/,
# calib/, launch/params/; stereo pairs drawn here). New inputs stay in build-fuzz/corpus/<target>,
# findings go to build-fuzz/artifacts/<target>/. Called by `make fuzz [FUZZ_SECONDS=N]
# [ARGS="world map ..."]`; figures in docs/hardening.md. Exits 1 when a target found something.
set -eo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build-fuzz}
JOBS=${JOBS:-$(nproc)}
FUZZ_SECONDS=${FUZZ_SECONDS:-600}
# Per-input limit [s]. 10 s flaked at nice 19 on the loaded 2-core machine (a map input that runs
# in 0.8 s alone timed out inside ASan's free quarantine); a real hang still stops the run.
FUZZ_TIMEOUT=${FUZZ_TIMEOUT:-30}
export PATH=/usr/bin:$PATH
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(world map scenario calibration param stereo)
if ! command -v clang++-14 >/dev/null || ! ls /usr/lib/llvm-14/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a \
  /usr/lib/llvm-14/lib/clang/*/include/omp.h >/dev/null 2>&1; then
  if [ "$(id -u)" -eq 0 ]; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends clang-14 \
      libclang-rt-14-dev libfuzzer-14-dev libomp-14-dev
  else
    echo "fuzz: needs clang 14 with libFuzzer: apt-get install clang-14 libclang-rt-14-dev libfuzzer-14-dev libomp-14-dev (OpenMP: Eigen and MRPT headers)"
    exit 2
  fi
fi
if [ ! -f "${BUILD}/Makefile" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S . -B "${BUILD}" -DEDGELOC_FUZZ=ON -DCATKIN_ENABLE_TESTING=OFF \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPYTHON_EXECUTABLE=/usr/bin/python3 \
    -DPython3_EXECUTABLE=/usr/bin/python3
fi
make -C "${BUILD}" -j"${JOBS}" $(printf '%s_fuzzer ' "${targets[@]}")

# Seeds from the shipped files.
seeds=${BUILD}/seeds
rm -rf "${seeds}"
mkdir -p "${seeds}"/{world,map,scenario,calibration,param,stereo}
for f in maps/*/world.yaml; do cp "$f" "${seeds}/world/$(basename "$(dirname "$f")")_world.yaml"; done
for f in maps/*/map.yaml; do cp "$f" "${seeds}/map/$(basename "$(dirname "$f")")_map.yaml"; done
for f in maps/*/scenarios/*.yaml; do
  cp "$f" "${seeds}/scenario/$(basename "$(dirname "$(dirname "$f")")")_$(basename "$f")"
done
for f in calib/*/*.yaml; do cp "$f" "${seeds}/calibration/$(basename "$(dirname "$f")")_$(basename "$f")"; done
printf 'rows: 6\ncols: 1\ndata:\n  - [0.1]\n  - [0.2]\n  - [1.1]\n  - [0]\n  - [0.3]\n  - [0]\n' \
  > "${seeds}/calibration/visp_pose.yaml"
cp launch/params/*.yaml "${seeds}/param/"
# Stereo pairs: dark vertical bars on a light wall, the right image shifted by a disparity.
/usr/bin/python3 - "${seeds}/stereo" <<'PY'
import os, sys
out = sys.argv[1]
for k, (w, h, disp) in enumerate([(96, 64, 6), (64, 48, 3), (111, 79, 12)]):
    def img(shift):
        rows = []
        for y in range(h):
            for x in range(w):
                bar = ((x + shift) // 12) % 3 == 0
                rows.append(40 if bar else 200 - y)
        return bytes(max(0, min(255, v)) for v in rows)
    data = bytes([w - 16, h - 16, 128, 128]) + img(0) + img(disp)
    open(os.path.join(out, f"bars_{k}.bin"), "wb").write(data)
PY

status=0
summary=()
for t in "${targets[@]}"; do
  corpus=${BUILD}/corpus/${t}
  art=${BUILD}/artifacts/${t}
  log=${BUILD}/fuzz-${t}.log
  mkdir -p "${corpus}" "${art}"
  echo "fuzz: ${t} for ${FUZZ_SECONDS} s"
  rc=0
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "${BUILD}/fuzz/${t}_fuzzer" -max_total_time="${FUZZ_SECONDS}" -timeout="${FUZZ_TIMEOUT}" -rss_limit_mb=2048 \
    -max_len=40000 -print_final_stats=1 -artifact_prefix="${art}/" "${corpus}" "${seeds}/${t}" \
    > "${log}" 2>&1 || rc=$?
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "${log}" | grep -o '[0-9]*$' || true)
  cov=$(grep -o 'cov: [0-9]*' "${log}" | tail -1 || true)
  found=$(find "${art}" -type f | wc -l)
  summary+=("${t}: exit ${rc}, ${runs:-?} runs, ${cov:-cov: ?}, corpus $(ls "${corpus}" | wc -l), ${found} artifact(s)")
  [ "${rc}" -ne 0 ] && status=1 && tail -30 "${log}"
done
printf 'fuzz: %s\n' "${summary[@]}"
exit ${status}
