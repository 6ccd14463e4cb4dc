#include <inkmat/material/merl_fits.h>

#include <fstream>
#include <map>
#include <sstream>

#include <inkmat/core/error.h>
#include <inkmat/core/input_file.h>

namespace inkmat {

namespace {

// Rows as maps from column name to text; errors name the file and line.
struct CsvRow {
  int line = 0;
  std::map<std::string, std::string> cells;
};

std::vector<CsvRow> read_csv(const std::string& path) {
  check_input_file(path, kTextFileLimit);
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the CSV file");
  std::string text;
  std::vector<std::string> header;
  std::vector<CsvRow> rows;
  int line_no = 0;
  while (std::getline(in, text)) {
    ++line_no;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.empty()) continue;
    std::vector<std::string> fields;
    std::stringstream ss(text);
    std::string f;
    while (std::getline(ss, f, ',')) fields.push_back(f);
    if (header.empty()) { header = fields; continue; }
    if (fields.size() != header.size())
      throw InputError(path, "line " + std::to_string(line_no), "expected " + std::to_string(header.size()) + " columns");
    CsvRow row;
    row.line = line_no;
    for (std::size_t i = 0; i < header.size(); ++i) row.cells[header[i]] = fields[i];
    rows.push_back(std::move(row));
  }
  return rows;
}

double number(const std::string& path, const CsvRow& row, const std::string& column) {
  const auto it = row.cells.find(column);
  if (it == row.cells.end()) throw InputError(path, "column " + column, "missing column");
  try {
    std::size_t used = 0;
    const double v = std::stod(it->second, &used);
    if (used != it->second.size()) throw std::invalid_argument("trailing text");
    return v;
  } catch (const std::exception&) {
    throw InputError(path, "line " + std::to_string(row.line) + ", column " + column, "expected a number, got '" + it->second + "'");
  }
}

}  // namespace

std::vector<NamedBrdf> load_ngan_fits(const std::string& path) {
  std::vector<NamedBrdf> out;
  for (const auto& row : read_csv(path)) {
    NamedBrdf b;
    b.name = row.cells.at("material");
    b.params.form = LafortuneForm::ngan;
    b.params.rho_d = {number(path, row, "rho_d_r"), number(path, row, "rho_d_g"), number(path, row, "rho_d_b")};
    LafortuneLobeParams lobe;
    const double cxy = number(path, row, "C_xy"), cz = number(path, row, "C_z");
    lobe.cxy = {cxy, cxy, cxy};
    lobe.cz = {cz, cz, cz};
    lobe.n = number(path, row, "n");
    lobe.rho_s = {number(path, row, "rho_s_r"), number(path, row, "rho_s_g"), number(path, row, "rho_s_b")};
    b.params.lobes.push_back(lobe);
    out.push_back(std::move(b));
  }
  return out;
}

std::vector<NamedBrdf> load_ngan_classic_fits(const std::string& path) {
  std::vector<NamedBrdf> out;
  for (const auto& row : read_csv(path)) {
    NamedBrdf b;
    b.name = row.cells.at("material");
    b.params.form = LafortuneForm::classic;
    b.params.rho_d = {number(path, row, "rho_d_r"), number(path, row, "rho_d_g"), number(path, row, "rho_d_b")};
    LafortuneLobeParams lobe;
    lobe.cxy = {number(path, row, "Cxy_r"), number(path, row, "Cxy_g"), number(path, row, "Cxy_b")};
    lobe.cz = {number(path, row, "Cz_r"), number(path, row, "Cz_g"), number(path, row, "Cz_b")};
    lobe.n = number(path, row, "n");
    b.params.lobes.push_back(lobe);
    out.push_back(std::move(b));
  }
  return out;
}

std::vector<NamedBrdf> load_pbrt_3lobe_fits(const std::string& path) {
  // Three rows per material (channels R, G, B); each lobe has its own exponent per channel in
  // the table, so each (lobe, channel) becomes its own classic lobe with the other channels off.
  std::map<std::string, NamedBrdf> by_name;
  std::vector<std::string> order;
  for (const auto& row : read_csv(path)) {
    const std::string name = row.cells.at("material");
    const std::string ch = row.cells.at("channel");
    const int c = ch == "R" ? 0 : ch == "G" ? 1 : ch == "B" ? 2 : -1;
    if (c < 0) throw InputError(path, "line " + std::to_string(row.line), "expected channel R, G or B");
    if (!by_name.count(name)) {
      order.push_back(name);
      by_name[name].name = name;
      by_name[name].params.form = LafortuneForm::classic;
      by_name[name].params.rho_d = {0, 0, 0};
    }
    NamedBrdf& b = by_name[name];
    const double rho = number(path, row, "rho_d");
    if (c == 0) b.params.rho_d.x = rho; else if (c == 1) b.params.rho_d.y = rho; else b.params.rho_d.z = rho;
    for (int k = 1; k <= 3; ++k) {
      const std::string p = "lobe" + std::to_string(k) + "_";
      LafortuneLobeParams lobe;
      lobe.cxy = {0, 0, 0};
      lobe.cz = {0, 0, 0};
      const double cxy = number(path, row, p + "Cxy"), cz = number(path, row, p + "Cz");
      if (c == 0) { lobe.cxy.x = cxy; lobe.cz.x = cz; }
      else if (c == 1) { lobe.cxy.y = cxy; lobe.cz.y = cz; }
      else { lobe.cxy.z = cxy; lobe.cz.z = cz; }
      lobe.n = number(path, row, p + "n");
      b.params.lobes.push_back(lobe);
    }
  }
  std::vector<NamedBrdf> out;
  for (const auto& n : order) out.push_back(by_name[n]);
  return out;
}

}  // namespace inkmat
