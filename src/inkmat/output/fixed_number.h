#pragma once
// Numbers as the output files print them (SVG, G-code): fixed three decimals without trailing
// zeros, "-0" as "0", a non-finite value as 0: compact, locale-free and deterministic, so that
// the same drawing gives the same bytes.
#include <cmath>
#include <cstdio>
#include <string>

namespace inkmat {

inline void append_fixed_number(std::string& out, double v) {
  if (!std::isfinite(v)) v = 0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  std::string s = buf;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  out += s;
}

inline std::string fixed_number(double v) {
  std::string s;
  append_fixed_number(s, v);
  return s;
}

}  // namespace inkmat
