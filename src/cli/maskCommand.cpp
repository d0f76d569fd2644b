// isubd mask: the exact mask of a (2N+4)-point n-ary scheme, as text or JSON.

#include "commands.h"

#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>

namespace isubd {
namespace cli {

namespace {

struct MaskCommandOptions {
    MaskOptions mask;
    std::string format = "text";
};

void PrintText(const mask::LagrangeMask& m) {
    std::cout << m.GetName() << ": n = " << m.GetArity() << ", 2N+4 = " << m.GetNumPoints()
              << " (N = " << m.GetHalfWidth() << "), tension "
              << (m.HasDefaultTension() ? "default (Lagrange)" : "user")
              << ", v = " << mask::ToString(m.GetVertexParameter()) << "\n";
    std::cout << "nodes:";
    for (int mu = m.GetFirstNode(); mu <= m.GetLastNode(); ++mu) {
        std::cout << ' ' << mu;
    }
    std::cout << "\n";
    for (int s = 0; s < m.GetArity(); ++s) {
        std::cout << "shift " << s << ":";
        mpz_class common = 1;
        for (const mask::Rational& w : m.GetRule(s)) {
            std::cout << ' ' << mask::ToString(w);
            mpz_lcm(common.get_mpz_t(), common.get_mpz_t(), w.get_den_mpz_t());
        }
        if (common != 1) {
            // The paper's way of printing a rule: integers over a common denominator.
            std::cout << "   = (";
            const char* separator = "";
            for (const mask::Rational& w : m.GetRule(s)) {
                std::cout << separator << mask::Rational(w * common).get_num();
                separator = " ";
            }
            std::cout << ")/" << common;
        }
        std::cout << "\n";
    }
    auto support = m.GetSupport();
    std::cout << "support: [" << support.first << ", " << support.second << "]\n";
    std::cout << "symbol: " << m.GetSymbol().ToString() << "\n";
    std::cout << "sum rule (2.2): " << (m.SatisfiesSumRule() ? "holds" : "FAILS") << "\n";
    std::cout << "reproduction degree: " << m.GetReproductionDegree() << "\n";
}

void PrintJson(const mask::LagrangeMask& m) {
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
    j["sum_rule"] = m.SatisfiesSumRule();
    j["reproduction_degree"] = m.GetReproductionDegree();
    std::cout << j.dump(2) << "\n";
}

} // namespace

Command AddMaskCommand(CLI::App& app) {
    auto options = std::make_shared<MaskCommandOptions>();
    CLI::App* sub = app.add_subcommand(
        "mask", "Print the exact mask of the (2N+4)-point n-ary interpolatory scheme");
    options->mask.AddTo(*sub);
    sub->add_option("--format", options->format, "text or json")
        ->check(CLI::IsMember({"text", "json"}))
        ->capture_default_str();
    return {sub, [options]() {
                mask::LagrangeMask m = options->mask.CreateMask();
                if (options->format == "json") {
                    PrintJson(m);
                } else {
                    PrintText(m);
                }
                return 0;
            }};
}

} // namespace cli
} // namespace isubd
