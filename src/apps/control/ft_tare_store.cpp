#include "apps/control/ft_tare_store.hpp"

#include <cmath>
#include <ctime>
#include <fstream>
#include <sstream>
#include <system_error>

namespace ius::apps {

std::optional<StoredTare> loadStoredTare(const std::filesystem::path& path, double max_age_s,
                                         std::string& why) {
  std::ifstream in(path);
  if (!in) {
    why = "no stored tare at '" + path.string() + "'";
    return std::nullopt;
  }
  std::string tag;
  double written_s = 0.0;
  StoredTare tare;
  in >> tag >> written_s;
  for (int k = 0; k < 6; ++k) in >> tare.offset[k];
  if (!in || tag != "ft_tare" || !tare.offset.allFinite() || !std::isfinite(written_s)) {
    why =
        "stored tare '" + path.string() + "' does not parse (expected 'ft_tare <time> 6 numbers')";
    return std::nullopt;
  }
  tare.age_s = static_cast<double>(std::time(nullptr)) - written_s;
  if (!(tare.age_s >= 0.0 && tare.age_s <= max_age_s)) {
    std::ostringstream text;
    text << "stored tare '" << path.string() << "' age = " << tare.age_s << " s is outside [0, "
         << max_age_s << "] s";
    why = text.str();
    return std::nullopt;
  }
  return tare;
}

std::string saveStoredTare(const std::filesystem::path& path, const ft::Wrench& offset) {
  const std::filesystem::path temporary = path.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    if (!out) return "cannot write '" + temporary.string() + "'";
    out.precision(17);
    out << "ft_tare " << std::time(nullptr);
    for (int k = 0; k < 6; ++k) out << ' ' << offset[k];
    out << '\n';
    if (!out.flush()) return "cannot write '" + temporary.string() + "'";
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) return "cannot rename '" + temporary.string() + "': " + error.message();
  return "";
}

}  // namespace ius::apps
