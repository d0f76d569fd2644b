#ifndef ISUBD_TOOLS_NAMES_H
#define ISUBD_TOOLS_NAMES_H

// The names the front ends give enumerated values ("osd-cpu", "paper", "json"), one table
// per enum: each name is written once, and parsing, CLI11's checks, help and output all read
// it from there. The CLI, the viewer and the Python package parse through these tables.

#include "isubd/far/refiner.h"
#include "isubd/io/meshIO.h"
#include "isubd/osd/evaluator.h"
#include "isubd/stencils/endMode.h"
#include "isubd/topology/fvarLinear.h"

#include <CLI/CLI.hpp>

#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

namespace isubd {
namespace tools {

/// "unknown value 'x' (expected a, b or c)": the reason a name is refused, without the option.
std::string GetUnknownNameMessage(const std::string& text, const std::vector<std::string>& names);

/// A CLI11 check that refuses any text but `names` with that reason (CLI11 prefixes the
/// option); help lists the names as CLI::IsMember does, "{a,b,c}".
CLI::Validator GetNameCheck(const std::vector<std::string>& names);

/// The names of an enum's values, in the order messages and help list them.
template <class T>
class NameTable {
public:
    struct Entry {
        const char* name;
        T value;
    };

    NameTable(std::initializer_list<Entry> entries)
        : _entries(entries) {}
    /// The names a lower layer already gives (osd::GetEvaluatorName), so that they stay its.
    NameTable(std::initializer_list<T> values, const char* (*getName)(T)) {
        for (T v : values) {
            _entries.push_back({getName(v), v});
        }
    }

    /// The value `text` names, or null.
    const T* Find(const std::string& text) const {
        for (const Entry& e : _entries) {
            if (text == e.name) {
                return &e.value;
            }
        }
        return nullptr;
    }
    /// The value `text` names; otherwise std::invalid_argument
    /// "<option>: unknown value 'x' (expected a, b or c)".
    T Parse(const std::string& option, const std::string& text) const {
        if (const T* value = Find(text)) {
            return *value;
        }
        throw std::invalid_argument(option + ": " + GetUnknownNameMessage(text, GetNames()));
    }
    /// The name of `value`; "?" for a value the table lacks.
    const char* GetName(T value) const {
        for (const Entry& e : _entries) {
            if (e.value == value) {
                return e.name;
            }
        }
        return "?";
    }
    std::vector<std::string> GetNames() const {
        std::vector<std::string> names;
        for (const Entry& e : _entries) {
            names.emplace_back(e.name);
        }
        return names;
    }
    /// CLI11's check of these names (GetNameCheck).
    CLI::Validator GetCheck() const { return GetNameCheck(GetNames()); }

private:
    std::vector<Entry> _entries;
};

/// --ends: "paper" or "polynomial" (stencils::GetEndModeName).
const NameTable<stencils::EndMode>& GetEndModeNames();
/// --fvar-linear: "none", "corners-only", "boundaries" or "all" (OpenSubdiv's
/// FVarLinearInterpolation).
const NameTable<topology::FVarLinear>& GetFVarLinearNames();
/// --split: "smooth" or "linear".
const NameTable<far::SplitRule>& GetSplitRuleNames();
/// --evaluator: "isubd", "osd-cpu", "osd-omp" or "far" (osd::GetEvaluatorName).
const NameTable<osd::EvaluatorKind>& GetEvaluatorNames();
/// --precision of stencil tables: "float" or "double".
const NameTable<io::Precision>& GetPrecisionNames();

/// What a report is written as: for people or for programs.
enum class ReportFormat { Text, Json };
/// --format of `isubd mask` and `isubd analyze`: "text" or "json".
const NameTable<ReportFormat>& GetReportFormatNames();

/// How a stencil table is written (docs/stencil-format.md).
enum class TableFormat { Binary, Json };
/// --format of `isubd stencils`: "binary" or "json".
const NameTable<TableFormat>& GetTableFormatNames();

} // namespace tools
} // namespace isubd

#endif // ISUBD_TOOLS_NAMES_H
