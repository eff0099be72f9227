#include "agents/ffsm_study/grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace proofline::agents::study {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct Aggregate {
  explicit Aggregate(std::size_t n)
      : haircut_low(n, kInfinity),
        haircut_high(n, -kInfinity),
        jv_bar_ratio(n, -kInfinity),
        sigma_star_low(n, kInfinity),
        counted(n, 0) {}
  std::vector<double> haircut_low, haircut_high, jv_bar_ratio, sigma_star_low;
  std::vector<int> counted;
  double star_net_gain = kInfinity;
  bool gain_defined = false;

  void add(const std::vector<GridPoint>& points, std::size_t reference) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      const GridPoint& p = points[i];
      if (!p.ok) continue;
      haircut_low[i] = std::min(haircut_low[i], p.sigma_gamma / p.sigma_J);
      haircut_high[i] = std::max(haircut_high[i], p.sigma_gamma / p.sigma_J);
      jv_bar_ratio[i] = std::max(jv_bar_ratio[i], p.jv_bar_ratio);
      sigma_star_low[i] = std::min(sigma_star_low[i], p.sigma_star);
      ++counted[i];
    }
    if (!points[reference].ok) return;
    for (std::size_t i = reference + 1; i < points.size(); ++i) {
      if (!points[i].ok) continue;
      star_net_gain = std::min(star_net_gain, points[i].sigma_star / points[reference].sigma_star);
      gain_defined = true;
    }
  }

  nlohmann::json metrics(const std::vector<double>& alphas) const {
    auto masked = [&](std::vector<double> values) {
      for (std::size_t i = 0; i < values.size(); ++i) {
        if (counted[i] == 0) values[i] = kNan;
      }
      return series("alpha", alphas, values);
    };
    return {{"haircut_low", masked(haircut_low)},
            {"haircut_high", masked(haircut_high)},
            {"jv_bar_ratio", masked(jv_bar_ratio)},
            {"sigma_star_low", masked(sigma_star_low)},
            {"star_net_gain", number_or_null(gain_defined ? star_net_gain : kNan)}};
  }
};

std::vector<std::string> laws_of(const Job& job) {
  std::vector<std::string> laws;
  if (job.has("mass_laws")) {
    laws = job.string_list_param("mass_laws");
    for (std::size_t i = 0; i < laws.size(); ++i) {
      check_mass_law_name(laws[i], job.origin(), job.param_path("mass_laws").index(i));
    }
  } else {
    laws.push_back(job.string_param("mass_law", "linear"));
    check_mass_law_name(laws[0], job.origin(), job.param_path("mass_law"));
  }
  return laws;
}

std::vector<Leg> legs_of(const Job& job) {
  std::vector<Leg> legs;
  if (job.has("legs")) {
    const std::vector<std::string> names = job.string_list_param("legs");
    for (std::size_t i = 0; i < names.size(); ++i) {
      legs.push_back(parse_leg(names[i], job.origin(), job.param_path("legs").index(i)));
    }
  } else {
    legs.push_back(
        parse_leg(job.string_param("leg", "fixed-bend"), job.origin(), job.param_path("leg")));
  }
  return legs;
}

std::string mass_label(const std::optional<double>& mass) {
  return mass ? "base " + short_number(*mass) + " kg" : "the model's base mass";
}

}  // namespace

Measurement measure_grid(const Job& job, const MeasureCombination& measure) {
  const std::vector<double> alphas = job.positive_list_param("alpha");
  const std::vector<std::string> laws = laws_of(job);
  std::vector<std::optional<double>> masses;
  if (job.has("base_masses")) {
    for (double m : job.positive_list_param("base_masses")) masses.emplace_back(m);
  } else {
    masses.emplace_back(std::nullopt);
  }
  const std::vector<JointAngles> standoffs =
      job.has("standoffs") ? job.standoff_list_param("standoffs")
                           : std::vector<JointAngles>{job.standoff_param("standoff")};
  const std::vector<Leg> legs = legs_of(job);
  const bool skeptic = job.document().value("role", std::string()) == "skeptic";

  std::size_t reference = 0;
  for (std::size_t i = 0; i < alphas.size(); ++i) {
    if (alphas[i] == 1.0) reference = i;
  }
  Aggregate all(alphas.size());
  std::map<std::pair<std::size_t, std::size_t>, Aggregate> groups;
  int failed = 0, measured = 0;
  for (std::size_t mass = 0; mass < masses.size(); ++mass) {
    for (std::size_t leg = 0; leg < legs.size(); ++leg) {
      Aggregate& group =
          groups.emplace(std::make_pair(mass, leg), Aggregate(alphas.size())).first->second;
      for (const std::string& law : laws) {
        for (const JointAngles& standoff : standoffs) {
          const std::vector<GridPoint> points =
              measure({law, masses[mass], standoff, legs[leg]}, alphas);
          for (const GridPoint& p : points) (p.ok ? measured : failed) += 1;
          all.add(points, reference);
          group.add(points, reference);
        }
      }
    }
  }
  Measurement out;
  out.metrics = all.metrics(alphas);
  if (skeptic) {
    for (const auto& [key, group] : groups) {
      const std::optional<double>& mass = masses[key.first];
      nlohmann::json params = {{"leg", leg_name(legs[key.second])}};
      if (mass) params["base_mass"] = *mass;
      out.variants.push_back(
          {{"label", mass_label(mass) + ", " + leg_name(legs[key.second]) + " leg"},
           {"params", params},
           {"metrics", group.metrics(alphas)}});
    }
  }
  out.notes["grid"] =
      std::to_string(laws.size()) + " mass laws x " + std::to_string(masses.size()) +
      " base masses x " + std::to_string(standoffs.size()) + " standoffs x " +
      std::to_string(legs.size()) + " legs x " + std::to_string(alphas.size()) + " alphas";
  out.notes["measured_points"] = measured;
  out.notes["failed_points"] = failed;
  out.notes["star_reference_alpha"] = alphas[reference];
  return out;
}

}  // namespace proofline::agents::study
