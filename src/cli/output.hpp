// The output layer of the subcommands: a command fills a Record (one set of
// named values) or a Table (columns and rows) and renders it here as JSON,
// CSV or aligned text, so that every subcommand writes numbers, nulls and
// CSV fields the same way. Free-form prose (headings, verdicts) stays in the
// commands; the figures go through these classes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common.hpp"

namespace rover_cli {

// One value: a whole number, a real, a string or null.
class Cell {
public:
    Cell() = default;  // null
    Cell(int v) : kind_(Kind::sint), i_(v) {}
    Cell(long v) : kind_(Kind::sint), i_(v) {}
    Cell(long long v) : kind_(Kind::sint), i_(v) {}
    Cell(unsigned v) : kind_(Kind::uint), u_(v) {}
    Cell(unsigned long v) : kind_(Kind::uint), u_(v) {}
    Cell(unsigned long long v) : kind_(Kind::uint), u_(v) {}
    Cell(double v) : kind_(Kind::real), d_(v) {}
    Cell(std::string v) : kind_(Kind::string), s_(std::move(v)) {}
    Cell(const char *v) : kind_(Kind::string), s_(v) {}

    // A number as a JSON number; a real that is not finite as null (JSON has
    // no NaN); a string as given (callers escape names with name()).
    ojson json() const;
    // Reals with 17 significant digits (they read back to the same double),
    // strings quoted when they hold a comma, a quote or a newline, null empty.
    std::string csv() const;
    // printf with a conversion that fits the kind: "%9d" for a whole number
    // (the length modifier is added here), "%10.2f" for a real, "%-20s" for a
    // string; null prints as "null" in the string width of the conversion.
    std::string text(const std::string &conversion) const;

private:
    enum class Kind { null, sint, uint, real, string };
    Kind kind_ = Kind::null;
    long long i_ = 0;
    unsigned long long u_ = 0;
    double d_ = 0.0;
    std::string s_;
};

// Where a column or field appears.
enum Show : unsigned { kText = 1u, kCsv = 2u, kJson = 4u, kAll = 7u };

struct Column {
    std::string key;         // JSON key and CSV header
    std::string header;      // header of the text table (empty: the key)
    std::string conversion;  // printf conversion of the text table, as Cell::text()
    unsigned show = kAll;
    // Text before this column in the text table (empty: the table's
    // separator), for layouts whose gaps are not all the same.
    std::string gap = "";
};

// Rows of values under named columns.
class Table {
public:
    explicit Table(std::vector<Column> columns) : columns_(std::move(columns)) {}
    // A row, one cell per column; `note` is appended to its text line only.
    Table &row(std::vector<Cell> cells, std::string note = "");

    // An array of objects, keys in column order.
    ojson json() const;
    // A header line of keys, then one line per row.
    std::string csv() const;
    // A header line (each header aligned to its column's width as printf
    // pads: right, or left for a "%-..." conversion), then the rows; columns
    // separated by `separator`. Without `header`, the rows only: for a
    // heading that spans several lines, which the command prints itself.
    std::string text(const std::string &separator = "  ", bool header = true) const;

private:
    std::vector<Column> columns_;
    std::vector<std::vector<Cell>> rows_;
    std::vector<std::string> notes_;
};

// One set of named values: a JSON object, or a CSV header and one row.
class Record {
public:
    Record &add(std::string key, Cell value, unsigned show = kAll);
    // Appends a JSON-only member (an object or array built by the caller).
    Record &add_json(std::string key, ojson value);

    ojson json() const;
    std::string csv() const;

private:
    struct Field {
        std::string key;
        Cell value;
        ojson raw;
        bool is_raw = false;
        unsigned show = kAll;
    };
    std::vector<Field> fields_;
};

// Pretty JSON on standard output, two-space indent, trailing newline; bytes
// that are not UTF-8 replaced (names are escaped before they get here).
// Every JSON output of the command ends here.
void out_json(const ojson &j);

// Summary statistics as a JSON object {"episodes", "mean", "sd", "se"}.
ojson summary_json(const rover_summary &s);

// A CSV field, quoted when it holds a comma, a quote or a newline.
std::string csv_field(const std::string &s);

}  // namespace rover_cli
