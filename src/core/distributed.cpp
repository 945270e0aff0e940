#include "opapack/core/distributed.hpp"

#include "opapack/core/error.hpp"

namespace opapack {

void DistConfig::validate() const {
  if (world == 0 || world > 1024) throw_usage("distributed world " + std::to_string(world) + " must be in 1..1024");
  if (rank >= world) {
    throw_usage("distributed rank " + std::to_string(rank) + " must be in 0.." + std::to_string(world - 1) + " for a world of " +
                std::to_string(world));
  }
  if (master_host.empty()) throw_usage("distributed master host is empty");
  if (master_port == 0) throw_usage("distributed master port 0 must be in 1..65535");
  if (!(peer_timeout_s >= 1 && peer_timeout_s <= 3600)) {
    throw_usage("distributed peer timeout " + std::to_string(peer_timeout_s) + " s must be in 1..3600");
  }
}

void parse_master(const std::string& host_port, DistConfig& config) {
  const auto colon = host_port.rfind(':');
  const auto bad = [&] { throw_usage("distributed master '" + host_port + "' is not HOST:PORT (port 1..65535)"); };
  if (colon == std::string::npos || colon == 0 || colon + 1 == host_port.size() || colon + 6 < host_port.size()) bad();
  unsigned long port = 0;
  for (std::size_t k = colon + 1; k < host_port.size(); ++k) {
    if (host_port[k] < '0' || host_port[k] > '9') bad();
    port = port * 10 + static_cast<unsigned long>(host_port[k] - '0');
  }
  if (port == 0 || port > 65535) bad();
  config.master_host = host_port.substr(0, colon);
  config.master_port = static_cast<std::uint16_t>(port);
}

}  // namespace opapack
