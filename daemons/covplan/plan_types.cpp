// plan_types.cpp - the planner and stop-rule names: one table each.
#include "plan_types.hpp"

#include "cov/common/core_status.hpp"

namespace cov {

namespace {

struct PlannerNameRow {
    PlannerKind kind;
    const char *name;
};
const PlannerNameRow kPlanners[] = {
    {PlannerKind::kAdaptive, "adaptive"},
    {PlannerKind::kLawnmower, "lawnmower"},
    {PlannerKind::kOverlap, "overlap"},
};

} // namespace

const char *planner_name(PlannerKind k) {
    for (const PlannerNameRow &r : kPlanners)
        if (r.kind == k)
            return r.name;
    return "?";
}

bool parse_planner(const std::string &s, PlannerKind *k) {
    for (const PlannerNameRow &r : kPlanners)
        if (s == r.name) {
            *k = r.kind;
            return true;
        }
    return false;
}

PlannerKind planner_from_name(const std::string &s) {
    PlannerKind k = PlannerKind::kAdaptive;
    if (parse_planner(s, &k))
        return k;
    std::string allowed;
    for (const PlannerNameRow &r : kPlanners)
        allowed += std::string(allowed.empty() ? "" : ", ") + r.name;
    throw ConfigError("[plan] planner = '" + s + "': not a planner (allowed: " + allowed + ")");
}

const char *stop_rule_name(StopRule r) {
    return r == StopRule::kExpectation ? "expectation" : "confident";
}

bool parse_stop_rule(const std::string &s, StopRule *r) {
    if (s == "expectation")
        *r = StopRule::kExpectation;
    else if (s == "confident")
        *r = StopRule::kConfident;
    else
        return false;
    return true;
}

namespace {
const char *const kOrders[] = {"sequential", "interlaced"}; // indexed by LawnmowerOrder
} // namespace

const char *lawnmower_order_name(LawnmowerOrder o) {
    return kOrders[static_cast<int>(o)];
}

bool parse_lawnmower_order(const std::string &s, LawnmowerOrder *o) {
    for (int i = 0; i < 2; i++)
        if (s == kOrders[i]) {
            *o = static_cast<LawnmowerOrder>(i);
            return true;
        }
    return false;
}

const char *select_rule_name(SelectRule r) {
    return r == SelectRule::kMaxBenefit ? "max_benefit" : "per_metre";
}

bool parse_select_rule(const std::string &s, SelectRule *r) {
    if (s == "max_benefit")
        *r = SelectRule::kMaxBenefit;
    else if (s == "per_metre")
        *r = SelectRule::kPerMetre;
    else
        return false;
    return true;
}

} // namespace cov
