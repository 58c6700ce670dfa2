#pragma once
// A verified F/T tare kept across restarts, with its age. After a restart the probe may rest in
// tissue, where a fresh tare would hide the contact force (0.00 N read against a true 0.40 N);
// the stored tare, taken out of contact by an earlier run, reads it right. Too old a tare is not
// used (the sensor drifts): the controller then starts untared. Not RT: file I/O.
//   ft_tare <unix time s> <fx> <fy> <fz> <tx> <ty> <tz>
#include <filesystem>
#include <optional>
#include <string>

#include "drivers/ft/ati_netft_can.hpp"

namespace ius::apps {

struct StoredTare {
  ft::Wrench offset = ft::Wrench::Zero();
  double age_s = 0.0;
};

// The stored tare if the file exists, parses and is at most max_age_s old; `why` says otherwise.
std::optional<StoredTare> loadStoredTare(const std::filesystem::path& path, double max_age_s,
                                         std::string& why);
// Writes atomically (temporary file, then rename). Returns an error text, empty on success.
std::string saveStoredTare(const std::filesystem::path& path, const ft::Wrench& offset);

}  // namespace ius::apps
