// The "name=value,name=value" list of Settings::ipopt_options, split in one place for the
// settings check, the option policy and the Ipopt adapter.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace uavrelay::sca {

struct NameValueItem {
  std::string text;         // the item as written between two commas
  bool has_equals = false;  // whether it holds a '='
  std::string name;         // before the first '=' (empty without one)
  std::string value;        // after it
};

// The items of `list` split at every ',': a trailing comma adds no item, an empty item between
// two commas (or before a leading one) is kept, so that the settings check can name it.
inline std::vector<NameValueItem> name_value_items(const std::string& list) {
  std::vector<NameValueItem> items;
  std::size_t pos = 0;
  while (pos < list.size()) {
    std::size_t comma = list.find(',', pos);
    if (comma == std::string::npos) comma = list.size();
    NameValueItem item;
    item.text = list.substr(pos, comma - pos);
    const std::size_t eq = item.text.find('=');
    if (eq != std::string::npos) {
      item.has_equals = true;
      item.name = item.text.substr(0, eq);
      item.value = item.text.substr(eq + 1);
    }
    items.push_back(std::move(item));
    pos = comma + 1;
  }
  return items;
}

}  // namespace uavrelay::sca
