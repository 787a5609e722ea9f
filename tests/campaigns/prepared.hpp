// A campaign parsed and prepared, kept together (tests of the campaigns library; helpers.hpp stays free of
// the libraries for tests/mpi, which runs the built program only).
#pragma once

#include <memory>
#include <nlohmann/json.hpp>

#include "campaigns/cases/cases.hpp"
#include "campaigns/file/campaign.hpp"

namespace campaign_test {

// A campaign parsed and prepared, kept together: a Prepared points at its Campaign (prepare refuses a
// temporary), so *parse_and_prepare(j) is safe within one expression and as a named object.
struct ParsedAndPrepared {
  std::unique_ptr<viaduct::campaigns::Campaign> campaign;
  std::unique_ptr<viaduct::campaigns::Prepared> prepared;
  const viaduct::campaigns::Prepared& operator*() const { return *prepared; }
};
inline ParsedAndPrepared parse_and_prepare(const nlohmann::json& j) {
  auto c = std::make_unique<viaduct::campaigns::Campaign>(viaduct::campaigns::parse_campaign(j));
  auto p = viaduct::campaigns::prepare(*c);
  return {std::move(c), std::move(p)};
}

}  // namespace campaign_test
