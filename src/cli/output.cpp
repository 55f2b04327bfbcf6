#include "output.hpp"

#include "../util/csv.hpp"

#include <cmath>
#include <cstdlib>

namespace rover_cli {

namespace {

// The width a printf conversion pads to ("%-10.2f" -> 10), 0 if none.
int conversion_width(const std::string &conversion) {
    std::size_t i = conversion.find('%');
    if (i == std::string::npos) return 0;
    ++i;
    while (i < conversion.size() && (conversion[i] == '-' || conversion[i] == '+' || conversion[i] == ' ' ||
                                     conversion[i] == '0' || conversion[i] == '#')) {
        ++i;
    }
    return std::atoi(conversion.c_str() + i);
}

// Inserts a length modifier before the conversion's last character ("%9d" -> "%9lld").
std::string with_length(const std::string &conversion, const char *length) {
    if (conversion.empty()) return conversion;
    std::string c = conversion;
    c.insert(c.size() - 1, length);
    return c;
}

bool shown(unsigned show, unsigned where) { return (show & where) != 0; }

const std::string &gap(const Column &c, const std::string &separator) { return c.gap.empty() ? separator : c.gap; }

}  // namespace

// Names are escaped where they are put in (name()); replace is the last line
// so that a missed one can never turn finished work into a type_error.
void out_json(const ojson &j) { out(j.dump(2, ' ', false, ojson::error_handler_t::replace) + "\n"); }

ojson summary_json(const rover_summary &s) {
    ojson j;
    j["episodes"] = s.episodes;
    j["mean"] = s.mean;
    j["sd"] = s.sd;
    j["se"] = s.se;
    return j;
}

std::string csv_field(const std::string &s) { return rover::util::csv_field(s); }

ojson Cell::json() const {
    switch (kind_) {
    case Kind::sint: return ojson(i_);
    case Kind::uint: return ojson(u_);
    case Kind::real: return std::isfinite(d_) ? ojson(d_) : ojson(nullptr);
    case Kind::string: return ojson(s_);
    case Kind::null: break;
    }
    return ojson(nullptr);
}

std::string Cell::csv() const {
    switch (kind_) {
    case Kind::sint: return std::to_string(i_);
    case Kind::uint: return std::to_string(u_);
    case Kind::real: return strf("%.17g", d_);
    case Kind::string: return csv_field(s_);
    case Kind::null: break;
    }
    return "";
}

std::string Cell::text(const std::string &conversion) const {
    // The conversions come from the commands' own column lists, never from input.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
    switch (kind_) {
    case Kind::sint: return strf(with_length(conversion, "ll").c_str(), i_);
    case Kind::uint: return strf(with_length(conversion, "ll").c_str(), u_);
    case Kind::real: return strf(conversion.c_str(), d_);
    case Kind::string: return strf(conversion.c_str(), s_.c_str());
    case Kind::null: break;
    }
    return strf("%*s", conversion_width(conversion), "null");
#pragma GCC diagnostic pop
}

Table &Table::row(std::vector<Cell> cells, std::string note) {
    cells.resize(columns_.size());
    rows_.push_back(std::move(cells));
    notes_.push_back(std::move(note));
    return *this;
}

ojson Table::json() const {
    ojson arr = ojson::array();
    for (const auto &r : rows_) {
        ojson o = ojson::object();
        for (std::size_t c = 0; c < columns_.size(); ++c) {
            if (shown(columns_[c].show, kJson)) o[columns_[c].key] = r[c].json();
        }
        arr.push_back(std::move(o));
    }
    return arr;
}

std::string Table::csv() const {
    std::string s, line;
    for (const Column &c : columns_) {
        if (shown(c.show, kCsv)) line += (line.empty() ? "" : ",") + csv_field(c.key);
    }
    s = line + "\n";
    for (const auto &r : rows_) {
        line.clear();
        bool first = true;
        for (std::size_t c = 0; c < columns_.size(); ++c) {
            if (!shown(columns_[c].show, kCsv)) continue;
            line += (first ? "" : ",") + r[c].csv();
            first = false;
        }
        s += line + "\n";
    }
    return s;
}

std::string Table::text(const std::string &separator, bool header) const {
    std::string s, line;
    bool first = true;
    for (const Column &c : columns_) {
        if (!shown(c.show, kText)) continue;
        // A left-aligned column ("%-20s") gets a left-aligned header.
        const bool left = c.conversion.size() > 1 && c.conversion[1] == '-';
        line += (first ? "" : gap(c, separator)) + strf(left ? "%-*s" : "%*s", conversion_width(c.conversion),
                                                (c.header.empty() ? c.key : c.header).c_str());
        first = false;
    }
    s = header ? line + "\n" : "";
    for (std::size_t r = 0; r < rows_.size(); ++r) {
        line.clear();
        first = true;
        for (std::size_t c = 0; c < columns_.size(); ++c) {
            if (!shown(columns_[c].show, kText)) continue;
            line += (first ? "" : gap(columns_[c], separator)) + rows_[r][c].text(columns_[c].conversion);
            first = false;
        }
        s += line + notes_[r] + "\n";
    }
    return s;
}

Record &Record::add(std::string key, Cell value, unsigned show) {
    fields_.push_back(Field{std::move(key), std::move(value), ojson(), false, show});
    return *this;
}

Record &Record::add_json(std::string key, ojson value) {
    fields_.push_back(Field{std::move(key), Cell(), std::move(value), true, kJson});
    return *this;
}

ojson Record::json() const {
    ojson o = ojson::object();
    for (const Field &f : fields_) {
        if (shown(f.show, kJson)) o[f.key] = f.is_raw ? f.raw : f.value.json();
    }
    return o;
}

std::string Record::csv() const {
    std::string header, row;
    bool first = true;
    for (const Field &f : fields_) {
        if (!shown(f.show, kCsv) || f.is_raw) continue;
        header += (first ? "" : ",") + csv_field(f.key);
        row += (first ? "" : ",") + f.value.csv();
        first = false;
    }
    return header + "\n" + row + "\n";
}

}  // namespace rover_cli
