#include <regex>
#include <set>
#include <stdexcept>

#include "emit/templates.hpp"

namespace maggi::templates {

std::string render(const std::string& template_name, const std::map<std::string, std::string>& values) {
  auto it = all().find(template_name);
  if (it == all().end()) throw std::invalid_argument("no template " + template_name);
  const std::string& t = it->second;
  static const std::regex placeholder("@([A-Z_]+)@");
  std::string out;
  std::set<std::string> used;
  auto begin = std::sregex_iterator(t.begin(), t.end(), placeholder);
  size_t last = 0;
  for (auto m = begin; m != std::sregex_iterator(); ++m) {
    std::string key = (*m)[1];
    auto v = values.find(key);
    if (v == values.end()) throw std::invalid_argument(template_name + ": no value for @" + key + "@");
    out += t.substr(last, m->position() - last) + v->second;
    last = m->position() + m->length();
    used.insert(key);
  }
  out += t.substr(last);
  for (const auto& [k, v] : values)
    if (!used.count(k)) throw std::invalid_argument(template_name + ": value " + k + " has no placeholder");
  return out;
}

}  // namespace maggi::templates
