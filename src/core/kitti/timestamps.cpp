#include "listereo/core/kitti/timestamps.h"

#include <cstdio>
#include <fstream>
#include <regex>
#include <stdexcept>

namespace listereo {
namespace {

constexpr std::int64_t kNsPerSecond = 1000000000;

/// Days from 1970-01-01 to y-m-d in the proleptic Gregorian calendar (the civil-from-days
/// arithmetic with eras of 400 years), so that no time zone or locale is involved.
std::int64_t daysFromCivil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

void civilFromDays(std::int64_t z, int& y, unsigned& m, unsigned& d) {
  z += 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const unsigned doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  d = doy - (153 * mp + 2) / 5 + 1;
  m = mp < 10 ? mp + 3 : mp - 9;
  y = static_cast<int>(static_cast<std::int64_t>(yoe) + era * 400 + (m <= 2));
}

}  // namespace

std::int64_t parseKittiTimestamp(const std::string& text) {
  static const std::regex format(R"(\s*(\d{4})-(\d{2})-(\d{2}) (\d{2}):(\d{2}):(\d{2})(?:\.(\d{1,9}))?\s*)");
  std::smatch m;
  if (!std::regex_match(text, m, format))
    throw std::invalid_argument("\"" + text + "\" is not a KITTI timestamp (YYYY-MM-DD HH:MM:SS.fffffffff)");
  const int year = std::stoi(m[1]);
  const unsigned month = std::stoul(m[2]), day = std::stoul(m[3]);
  const int hour = std::stoi(m[4]), minute = std::stoi(m[5]), second = std::stoi(m[6]);
  if (month < 1 || month > 12 || day < 1 || day > 31 || hour > 23 || minute > 59 || second > 60)
    throw std::invalid_argument("\"" + text + "\" has a field out of range");
  std::string frac = m[7].matched ? m[7].str() : "";
  frac.resize(9, '0');
  const std::int64_t seconds =
      daysFromCivil(year, month, day) * 86400 + static_cast<std::int64_t>(hour) * 3600 + minute * 60 + second;
  return seconds * kNsPerSecond + std::stoll(frac);
}

std::string formatKittiTimestamp(std::int64_t stamp_ns) {
  std::int64_t seconds = stamp_ns / kNsPerSecond, ns = stamp_ns % kNsPerSecond;
  if (ns < 0) {
    ns += kNsPerSecond;
    --seconds;
  }
  std::int64_t days = seconds / 86400, sod = seconds % 86400;
  if (sod < 0) {
    sod += 86400;
    --days;
  }
  int y;
  unsigned mo, d;
  civilFromDays(days, y, mo, d);
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%04d-%02u-%02u %02d:%02d:%02d.%09lld", y, mo, d, static_cast<int>(sod / 3600),
                static_cast<int>(sod / 60 % 60), static_cast<int>(sod % 60), static_cast<long long>(ns));
  return buf;
}

std::vector<std::int64_t> readKittiTimestamps(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open timestamps file " + path);
  std::vector<std::int64_t> stamps;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      stamps.push_back(parseKittiTimestamp(line));
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": " + e.what());
    }
  }
  return stamps;
}

}  // namespace listereo
