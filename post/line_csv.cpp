// line.csv reader (see line_csv.hpp).
#include "post/line_csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "post/error.hpp"

namespace tamale::post {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(line);
  while (std::getline(in, item, ',')) {
    const auto b = item.find_first_not_of(" \t\r"), e = item.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : item.substr(b, e - b + 1));
  }
  return out;
}

}  // namespace

std::vector<LineSnapshot> read_line_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open");
  std::vector<LineSnapshot> out;
  std::map<std::string, int> col;
  std::string line;
  int line_no = 0;
  const char* required[] = {"x", "y", "z", "s", "rho", "p", "e", "ux", "uy", "uz"};
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line.front() == '#') continue;
    const std::vector<std::string> fields = split(line);
    if (col.empty()) {
      for (std::size_t k = 0; k < fields.size(); ++k) col[fields[k]] = static_cast<int>(k);
      for (const char* name : required)
        if (!col.count(name))
          throw InputError(file.string() + ":" + std::to_string(line_no) + ": no column '" + name +
                           "' (expected probe,t,x,y,z,s,rho,p,e,ux,uy,uz)");
      continue;
    }
    if (fields.size() != col.size())
      throw InputError(file.string() + ":" + std::to_string(line_no) + ": expected " + std::to_string(col.size()) +
                       " fields, found " + std::to_string(fields.size()));
    const auto value = [&](const char* name, double fallback) {
      const auto it = col.find(name);
      if (it == col.end()) return fallback;
      const std::string& f = fields[static_cast<std::size_t>(it->second)];
      double v = 0;
      const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
      if (ec != std::errc() || end != f.data() + f.size() || !std::isfinite(v))
        throw InputError(file.string() + ":" + std::to_string(line_no) + ": column '" + name + "' is not a finite number ('" +
                         f + "')");
      return v;
    };
    const int probe = static_cast<int>(value("probe", 0));
    const double t = value("t", 0);
    if (out.empty() || out.back().probe != probe || out.back().t != t) {
      out.emplace_back();
      out.back().probe = probe;
      out.back().t = t;
    }
    LineSnapshot& s = out.back();
    s.x.push_back(value("x", 0));
    s.y.push_back(value("y", 0));
    s.z.push_back(value("z", 0));
    s.s.push_back(value("s", 0));
    s.rho.push_back(value("rho", 0));
    s.p.push_back(value("p", 0));
    s.e.push_back(value("e", 0));
    s.ux.push_back(value("ux", 0));
    s.uy.push_back(value("uy", 0));
    s.uz.push_back(value("uz", 0));
  }
  if (col.empty()) throw InputError(file.string() + ": empty (no header line)");
  if (out.empty()) throw InputError(file.string() + ": no samples after the header");
  return out;
}

}  // namespace tamale::post
