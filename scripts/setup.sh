#!/usr/bin/env bash
# Installs every Debian package visim needs to build, test and plot. Safe to run twice;
# works as root or through sudo. Nothing is downloaded outside Debian's archive.
set -euo pipefail

PACKAGES=(
  bazel-bootstrap bazel-rules-java
  g++ libeigen3-dev libabsl-dev nlohmann-json3-dev libopencv-dev
  libgtest-dev libgmock-dev libbenchmark-dev libembree-dev libtinyobjloader-dev
  python3 python3-matplotlib clang-format clang-14 libfuzzer-14-dev
  slurmd slurmctld slurm-client munge
  # ROS 1 bag output (the "rosbag" sink; visim builds without them, leaving that sink out)
  libroscpp-core-dev libsensor-msgs-dev libgeometry-msgs-dev libnav-msgs-dev libstd-msgs-dev
  libroslz4-dev libbz2-dev python3-rosbag python3-numpy python3-opencv
  # Readers somebody else wrote, for the format tests (PyYAML and OpenCV FileStorage)
  python3-yaml
  # OpenVINS and Kalibr YAML files read by the importer (base/yaml_file)
  libyaml-dev
  # gzip-compressed CSV outputs, and the readers that prove them (pandas, numpy)
  zlib1g-dev python3-pandas
  # PNG frames written and PNG/JPEG textures read by visim itself (io/png_file, io/jpeg_file)
  libpng-dev libjpeg62-turbo-dev
)

if [ "$(id -u)" -eq 0 ]; then
  SUDO=()
elif command -v sudo >/dev/null 2>&1; then
  SUDO=(sudo)
else
  echo "setup.sh: needs root or sudo to install Debian packages" >&2
  exit 1
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup.sh: installing ${missing[*]}"
  "${SUDO[@]}" apt-get update -qq
  "${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup.sh: all packages present"
fi
