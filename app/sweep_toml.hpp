// The TOML of a sweep file (app/sweep_spec.hpp), read piece by piece: where a node is (the file
// and line every message names), the config keys of a [sweep.set], [sweep.grid], [[sweep.zip]] or
// [[sweep.point]] table in file order, a value as TOML text (what io::apply_value reads back) and
// as it appears in a directory name, and the [sweep.NAME] tables. Errors are InputError (exit 2).
#pragma once

#include <toml++/toml.h>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/sweep_spec.hpp"

namespace densa::app::sweep_file {

// One "section.key" = value of a sweep table.
struct Entry {
  std::string key;  // "section.key"
  const toml::node* node;
};

int line_of(const toml::node& n);

// "FILE line L" (or "FILE" for a node without a source position).
std::string at(const std::string& file, const toml::node& n);

// Whether `a` comes before `b` in the file.
bool before(const toml::node* a, const toml::node* b);

// The default value of config key "section.key" (nullptr: not a config key).
const nlohmann::json* default_of(const std::string& key);

// The entries of a [sweep.set]/[sweep.grid]/[[sweep.zip]]/[[sweep.point]] table in file order:
// "section.key" = value (quoted) or section.key = value (a dotted key: a nested table). Keys
// that are not config keys are refused here, naming the line; `extra_keys` are skipped.
std::vector<Entry> entries(const toml::table& t, const std::string& file,
                           const std::string& table_name,
                           const std::vector<std::string>& extra_keys = {});

// A number as TOML text that reads back to the same double: "0.5", "3.0", "nan", "-inf".
std::string float_text(double v);

// A TOML value as TOML text (what io::apply_value reads back); `where` names it in the error.
std::string toml_text(const toml::node& n, const std::string& where);

// A TOML value as it appears in a directory name (app/sweep_run_name.hpp).
std::string label_text(const toml::node& n);

// The value of a key given one value ([sweep.set], [[sweep.point]]).
SweepValue single_value(const Entry& e, const std::string& file);

// Refuses a key of [sweep] that a sweep file does not have.
void check_sweep_keys(const toml::table& sweep, const std::string& file);

// The table [sweep.NAME] (nullptr: none).
const toml::table* table_at(const toml::table& sweep, const char* name, const std::string& file);

// The tables of [[sweep.NAME]] (an array of tables; a single [sweep.NAME] table is one).
std::vector<const toml::table*> tables_at(const toml::table& sweep, const char* name,
                                          const std::string& file);

}  // namespace densa::app::sweep_file
