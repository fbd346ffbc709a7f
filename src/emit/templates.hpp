// File skeletons from templates/ (compiled into the binary) and their one rendering rule:
// every `@NAME@` is replaced by its value; a placeholder without a value, or a value without a
// placeholder, is an error (so a template and its emitter cannot drift apart silently).
#pragma once
#include <map>
#include <string>

namespace maggi::templates {

const std::map<std::string, std::string>& all();

std::string render(const std::string& template_name, const std::map<std::string, std::string>& values);

}  // namespace maggi::templates
