#pragma once
/// @file Where the package's data and config live at run time (ROS-free, so the core tools use it too).
///
/// Tools never compile a source-tree path in: they find the package's share folder the way the
/// ROS tools do, so that a source checkout, a devel space and an install space all work.

#include <string>

namespace listereo::util {

/// The listereo package folder (the one holding package.xml, config/, models/), first of:
///  1. $LISTEREO_SHARE_DIR (an override for packaging or tests);
///  2. <prefix>/share/listereo when the running executable is <prefix>/lib/listereo/<tool>
///     (an install space: the tool's own package, whatever the environment says);
///  3. the first `listereo` package on $ROS_PACKAGE_PATH (an entry, or a folder directly in one),
///     as `rospack find listereo` would for a sourced devel space.
/// Throws std::runtime_error naming what was tried when none holds listereo's package.xml.
std::string packageDir();

/// packageDir() + "/" + relative, which must exist (else std::runtime_error naming the path and
/// the package folder it was looked for in).
std::string packageFile(const std::string& relative);

}  // namespace listereo::util
