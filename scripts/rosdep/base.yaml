# System (non-ROS) rosdep keys this package's package.xml uses, with their Debian names, as
# rosdistro's rosdep/base.yaml defines them (that file is on the network; Debian ships only the
# ROS keys, /usr/share/python3-rosdep2/debian.yaml). scripts/check_rosdep_keys.sh resolves
# package.xml with rosdep against Debian's file plus this one, offline: a key missing from both
# (a typo, or a name like `opencv` that is no rosdep key) fails. Add a key here only as base.yaml has it.
eigen:
  debian: [libeigen3-dev]
gtest:
  debian: [libgtest-dev]
libopencv-dev:
  debian: [libopencv-dev]
libpcl-all-dev:
  debian: [libpcl-dev]
nlohmann-json-dev:
  debian: [nlohmann-json3-dev]
yaml-cpp:
  debian: [libyaml-cpp-dev]
