#pragma once
/// @file Condition types of droidlet's DSL that need no memory: NEVER, TIME, AND, OR, NOT, and
/// a task's run count ("3 times"). Memory and comparator conditions are built by the interpreter
/// with make_condition().

#include <memory>
#include <string>
#include <vector>

#include "droidlet/task/condition.hpp"

namespace droidlet::task {

class Task;

/// How a measured value is compared with a reference.
enum class Comparison { kGreater, kGreaterEqual, kLess, kLessEqual, kEqual, kNotEqual };

/// Parses droidlet's comparison names ("GREATER_THAN", "LESS_THAN_EQUAL", ...); throws
/// ParseError otherwise.
Comparison parse_comparison(const std::string& name);
/// `left cmp right`; kEqual/kNotEqual use `tolerance`.
bool compare(double left, Comparison cmp, double right, double tolerance = 1e-9);

/// Holds once `seconds` of agent time have passed (compared with `cmp`) since it was first
/// checked, i.e. since the task it gates started.
std::shared_ptr<Condition> time_condition(double seconds, Comparison cmp = Comparison::kGreaterEqual);
/// All of `parts` hold (an empty list holds).
std::shared_ptr<Condition> all_of(std::vector<std::shared_ptr<Condition>> parts);
/// Any of `parts` holds (an empty list does not).
std::shared_ptr<Condition> any_of(std::vector<std::shared_ptr<Condition>> parts);
/// `part` does not hold.
std::shared_ptr<Condition> negate(std::shared_ptr<Condition> part);
/// The task's run count compared with `n` (the DSL's RUN_COUNT of THIS); the task must outlive
/// the condition (it does when the condition is the task's own).
std::shared_ptr<Condition> run_count_condition(const Task& task, Comparison cmp, std::uint64_t n);

}  // namespace droidlet::task
