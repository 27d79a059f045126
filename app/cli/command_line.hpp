#pragma once
// What every command's command line shares: the options that name the data (DATA, --var,
// --time, --grid) registered with one wording, limits checked through core's Limits, an
// option's value that is another option refused, and CLI11's errors in the project's words.
#include <CLI/CLI.hpp>
#include <string>

#include "atmoglobe/core/parse.hpp"

namespace atmo::app {

/** @brief A CLI11 check that a number lies within @p limits, shown in --help as [min, max]. */
template <typename T>
CLI::Validator within(const Limits<T>& limits) {
  return CLI::Range(limits.min, limits.max);
}

/** @brief A CLI11 check that a number is a vertical exaggeration: 0 < k ≤ geo::kMaxExaggeration. */
CLI::Validator exaggerationCheck();

/** @brief What names a variable of a dataset at a time, as typed (probe, section). */
struct DataText {
  std::string data;
  std::string variable;  // empty: data::defaultVariable
  double time = 0.0;  // a fraction blends two steps
  std::string date;   // --time as a date of the data's time axis; empty: the step above
  std::string grid;   // synthetic:isabel's
  bool resample = false;  // --resample: a map projection's lattice onto lon/lat
};

/** @brief DATA (required), --var, --time and --grid into @p text. */
void addDataOptions(CLI::App& command, DataText& text);

/** @brief The DATA argument (a file, a folder of Isabel files, or synthetic:isabel). */
CLI::Option* addDataArgument(CLI::App& command, std::string& data, bool required);
/** @brief The help of a transfer-function option: "@p what: a preset (every preset's name) or
 * FILE.json (@p defaultWords)". */
std::string transferHelp(const std::string& what, const std::string& defaultWords);

/** @brief What every command's help says DATA is (data::openDataset takes each). */
inline constexpr const char* kDataWords =
    "A NetCDF file (CF or WRF output), a folder of Isabel VARfNN.bin[.gz] files, or "
    "synthetic:isabel[:detail[=SEED]] or synthetic:global (with --grid)";

/** @brief What --var's help says of its default (data::defaultVariable). */
inline constexpr const char* kDefaultVariableWords =
    "default: QCLOUD where the data has it, else its first 3D variable";
/** @brief --var, the variable (its default said). */
CLI::Option* addVariableOption(CLI::App& command, std::string& variable);
/** @brief What --time's help says. */
inline constexpr const char* kTimeWords =
    "Time: a step, 0-based (fractions blend two steps; default 0), or a date and time of the "
    "data's time axis, YYYY-MM-DD[THH:MM[:SS]][Z] in UTC (between two steps: blended)";
/** @brief --time: a step (0-based; a fraction blends two) into @p time, or a date and time of
 * the data's time axis into @p date (resolved once the data is open: resolveTime). */
CLI::Option* addTimeOption(CLI::App& command, double& time, std::string& date);
/** @brief --grid, the synthetic storm's grid NXxNYxNZ. */
CLI::Option* addGridOption(CLI::App& command, std::string& grid);
/** @brief --resample: a grid on a map projection's lattice (WRF's Lambert, polar
 * stereographic) resampled onto longitude/latitude axes instead of sampled on it. */
CLI::Option* addResampleOption(CLI::App& command, bool& resample);

/**
 * @brief Every option of @p command that takes a value refuses a value that is another option
 * ("--camera --out x.png": the camera's value is missing), instead of taking it and reporting
 * the option after it missing. Negative numbers ("-74.5") start with one dash and pass.
 */
void refuseOptionsAsValues(CLI::App& command);

/**
 * @brief CLI11's wording in the project's: "Could not convert: --vscale = --out" becomes
 * "--vscale '--out': expected a number (the value is missing)", "--out: At Most 1 required but
 * received 2" becomes "--out: given 2 times; expected it once".
 */
std::string parseErrorText(const CLI::ParseError& e);

/** @p text "A-B" (or "A"), 1-based steps within 1 … @p last; empty: all of them. A usage
 * error names --steps. (make-isabel, make-global.) */
Result<std::pair<std::size_t, std::size_t>> parseStepSpan(const std::string& text,
                                                          std::size_t last);

/** A half-open range [first, end) of indices (frames, steps). */
struct IndexRange {
  std::size_t first = 0, end = 0;
};
/**
 * @p range "A:B" (half open, B optional: to the end; empty: all @p total) and @p shard "K/N"
 * (the K-th of N contiguous shares of it, 0-based; empty: all) of @p total indices. Errors
 * name @p option (or --shard) and say what the indices are (@p what: "the film's frames").
 */
Result<IndexRange> indexRange(const std::string& range, const std::string& shard,
                              std::size_t total, const std::string& option,
                              const std::string& what);

}  // namespace atmo::app
