#pragma once

// The JSON-lines format of cbfnav-qp (docs/cbfnav_qp.md): one QP per line in, one result per
// line out. A small library beside the app (cbfnav_qp_json), so that the app, its test and the
// fuzz target share it while the solver library stays free of JSON.

#include <string>

#include <nlohmann/json.hpp>

#include "cbfnav/solvers/qp_problem.h"
#include "cbfnav/solvers/qp_result.h"

namespace cbfnav::qp_json {

using solvers::QpProblem;
using solvers::QpResult;

/// Parses one input line {"u_nom": [..], "A": [[..], ..], "b": [..], "lo": [..], "hi": [..]}
/// (plus an optional "id" of any type, echoed back) into *problem and *id. Returns an empty
/// string on success, otherwise what is wrong (malformed JSON, a missing or unknown key, a
/// value that is not an array of numbers, ragged rows). Sizes and finiteness are left to
/// ValidateQpProblem.
std::string ParseProblemLine(const std::string& line, QpProblem* problem, nlohmann::ordered_json* id);

/// The output line, keys in this order: {"u": [..], "status": "..", "iterations": ..,
/// "solve_time_s": .., "objective": .., "message": ".."} (plus "id" when given). u and objective
/// are given only for a solved problem ([] and null otherwise).
nlohmann::ordered_json ResultLine(const QpResult& result, const nlohmann::ordered_json& id);

/// The output line for a line that never reached a solver.
nlohmann::ordered_json InvalidInputLine(const std::string& message,
                                        const nlohmann::ordered_json& id);

}  // namespace cbfnav::qp_json
