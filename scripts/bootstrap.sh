#!/usr/bin/env bash
# Bootstrap the rigtwin workspace idempotently: .venv with pinned wheels (ROS 2 Jazzy from PyPI),
# CMake exports of the wheels pointed at this venv, and the colcon build of ros_ws.
# Each step leaves a stamp and is skipped when its inputs have not changed.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
venv="$root/.venv"
python=${PYTHON:-python3}

# The HTML-report test renders in headless Chromium, a Debian package (not a Python wheel).
if [ ! -x /usr/bin/chromium ]; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "bootstrap: installing Debian's chromium (for the report rendering test)" >&2
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
  else
    echo "bootstrap: /usr/bin/chromium is missing; install Debian's chromium for the report test" >&2
  fi
fi

lock_hash=$(sha256sum requirements.lock | cut -c1-16)
if [ ! -f "$venv/.rigtwin-lock-$lock_hash" ]; then
  echo "bootstrap: creating $venv from requirements.lock" >&2
  [ -x "$venv/bin/python" ] || "$python" -m venv "$venv"
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r requirements.lock
  rm -f "$venv"/.rigtwin-lock-* "$venv/.rigtwin-cmake-patched"
  touch "$venv/.rigtwin-lock-$lock_hash"
fi

if [ ! -f "$venv/.rigtwin-cmake-patched" ]; then
  # The wheels' exported CMake targets name their build host's Python; point them at ours.
  py_inc=$("$venv/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["include"])')
  np_inc=$("$venv/bin/python" -c 'import numpy; print(numpy.get_include())')
  # (grep finds nothing in a venv patched before: not an error)
  { grep -rlZ --include='*.cmake' '/opt/python/cp311-cp311' "$venv/share" || true; } | xargs -0 -r sed -i \
    -e "s#/opt/python/cp311-cp311/lib/python3.11/site-packages/numpy/_core/include#$np_inc#g" \
    -e "s#/opt/python/cp311-cp311/include/python3.11#$py_inc#g"
  touch "$venv/.rigtwin-cmake-patched"
fi

# Rebuild the workspace when any package source changed since the last build.
stamp="$root/ros_ws/install/.rigtwin-build-stamp"
sources=$(find -L ros_ws/src -path '*/__pycache__' -prune -o -type f \
  \( -name '*.py' -o -name '*.msg' -o -name '*.yaml' -o -name '*.xml' -o -name '*.txt' -o -name '*.cfg' -o -name '*.json' \) -print \
  | LC_ALL=C sort)
src_hash=$(cat $sources | sha256sum | cut -c1-16)
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$src_hash" ]; then
  echo "bootstrap: colcon build of ros_ws" >&2
  (
    cd ros_ws
    export AMENT_PREFIX_PATH="$venv"
    export PATH="$venv/bin:$PATH"
    unset CMAKE_PREFIX_PATH
    "$venv/bin/colcon" --log-base log build --base-paths src --build-base build --install-base install \
      --cmake-args -DPython3_EXECUTABLE="$venv/bin/python" -DBUILD_TESTING=OFF \
      > "$root/ros_ws/colcon-build.log" 2>&1 || { tail -40 "$root/ros_ws/colcon-build.log" >&2; exit 1; }
  )
  echo "$src_hash" > "$stamp"
fi
