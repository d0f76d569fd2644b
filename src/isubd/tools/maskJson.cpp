#include "isubd/tools/maskJson.h"

#include <nlohmann/json.hpp>

namespace isubd {
namespace tools {

std::string GetMaskJson(const mask::LagrangeMask& m) {
    nlohmann::ordered_json j;
    j["arity"] = m.GetArity();
    j["points"] = m.GetNumPoints();
    j["name"] = m.GetName();
    nlohmann::ordered_json tensions = nlohmann::ordered_json::array();
    for (const mask::Rational& a : m.GetTensions()) {
        tensions.push_back(mask::ToString(a));
    }
    j["tensions"] = tensions;
    j["default_tension"] = m.HasDefaultTension();
    j["vertex_parameter"] = mask::ToString(m.GetVertexParameter());
    nlohmann::ordered_json rules = nlohmann::ordered_json::array();
    for (int s = 0; s < m.GetArity(); ++s) {
        nlohmann::ordered_json rule;
        rule["shift"] = s;
        nlohmann::ordered_json nodes = nlohmann::ordered_json::array();
        nlohmann::ordered_json weights = nlohmann::ordered_json::array();
        for (int mu = m.GetFirstNode(); mu <= m.GetLastNode(); ++mu) {
            nodes.push_back(mu);
            weights.push_back(mask::ToString(m.GetWeight(s, mu)));
        }
        rule["nodes"] = nodes;
        rule["weights"] = weights;
        rules.push_back(rule);
    }
    j["rules"] = rules;
    auto support = m.GetSupport();
    j["support"] = {support.first, support.second};
    j["symbol"] = m.GetSymbol().ToString();
    j["sum_rule"] = m.SatisfiesSumRule();
    j["reproduction_degree"] = m.GetReproductionDegree();
    return j.dump(2);
}

} // namespace tools
} // namespace isubd
