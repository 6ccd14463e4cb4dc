// `inkmat schema`: the settings sections' tables (commands.h), as docs/SCENE.md shows them.
#include "commands.h"

#include <fstream>
#include <iostream>
#include <sstream>

#include <inkmat/core/error.h>
#include <inkmat/core/input_file.h>
#include <inkmat/core/image_io.h>
#include <inkmat/core/settings_table.h>
#include <inkmat/ink/style.h>
#include <inkmat/scene/analysis_settings.h>

namespace inkmat_cli {

std::vector<std::pair<std::string, std::string>> settings_tables_markdown() {
  return {{"analysis", inkmat::analysis_table().markdown_table()}, {"style", inkmat::style_table().markdown_table()}};
}

void add_schema_args(CLI::App& cmd, SchemaArgs& a) {
  cmd.add_option("section", a.section, "print this section's table: style or analysis")
      ->check(CLI::IsMember({"style", "analysis"}));
  cmd.add_option("--update-docs", a.update_docs,
                 "rewrite the generated tables (<!-- BEGIN generated: SECTION --> blocks) of this file in place, "
                 "e.g. docs/SCENE.md");
}

int run_schema(const SchemaArgs& a) {
  if (a.section.empty() == a.update_docs.empty())
    throw inkmat::InputError("", "schema", "expected a section (style or analysis) or --update-docs FILE");
  if (!a.section.empty()) {
    for (const auto& [name, table] : settings_tables_markdown())
      if (name == a.section) std::cout << table;
    return 0;
  }
  const std::string before = inkmat::read_input_file(a.update_docs, inkmat::kTextFileLimit);
  std::string doc = before;
  for (const auto& [name, table] : settings_tables_markdown())
    doc = inkmat::replace_generated_block(doc, name, table, a.update_docs);
  if (doc != before) inkmat::write_text_atomically(a.update_docs, doc);
  std::cerr << (doc != before ? "updated " : "unchanged ") << a.update_docs << "\n";
  return 0;
}

}  // namespace inkmat_cli
