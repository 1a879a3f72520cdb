#!/usr/bin/env bash
# Builds the message fuzz test (test/rosio/test_message_fuzz.cpp) with AddressSanitizer and
# UndefinedBehaviorSanitizer in its own workspace (.ws_asan, or $LISTEREO_WS) and runs it once;
# any sanitizer report fails (halt_on_error). Only the fuzz test and the libraries it links
# (listereo_core, listereo_rosio) are built: the network is not on this path.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
export LISTEREO_WS="${LISTEREO_WS:-$root/.ws_asan}"
flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
"$root/scripts/build.sh" test_rosio_message_fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS=$flags" "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" \
  "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=address,undefined"
# Leak checking is off: ROS's and OpenCV's static singletons are reported as leaks at exit.
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
fuzz=$(find "$LISTEREO_WS/devel" -name test_rosio_message_fuzz -type f -perm -u+x | head -n 1)
exec "$fuzz"
