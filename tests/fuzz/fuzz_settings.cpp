// libFuzzer target: the settings reader (ink/style.h: parse_draw_settings) — the
// NAME.settings.json that `--settings FILE` reads back — with its style section.
#include <cstdint>
#include <string>

#include <inkmat/core/error.h>
#include <inkmat/core/json_reader.h>
#include <inkmat/ink/style.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  inkmat_fuzz::init_fuzz_process();
  inkmat_fuzz::apply_fuzz_budget();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const inkmat::DrawSettings settings = inkmat::parse_draw_settings(inkmat::parse_json_text(text, "settings.json"), "settings.json");
    // Written back and read again, a style is the same style (style.h's round trip).
    if (settings.style) {
      const inkmat::InkStyle s = inkmat::parse_style(*settings.style, "settings.json", "style", 1);
      if (!(inkmat::parse_style(inkmat::style_to_json(s), "written", "style", 1) == s)) __builtin_trap();
    }
  } catch (const inkmat::InputError&) {
  }
  return 0;
}
