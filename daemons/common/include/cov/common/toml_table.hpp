// toml_table.hpp - strict reader for one table of the config file (toml++).
//
// Every key read is checked for type and range; after reading, finish() refuses
// any key of the table that was not read (a typo must not silently fall back to
// a default). Errors throw cov::ConfigError whose message names "[table] key".
// Start-up only: exceptions are caught in main().
#ifndef COV_COMMON_TOML_TABLE_HPP
#define COV_COMMON_TOML_TABLE_HPP

#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>

#include <toml++/toml.h>

#include "cov/common/core_status.hpp" // cov::ConfigError: what() names the table and key

namespace cov {

/** Parse a TOML file; throws ConfigError with the parser's message. */
toml::table parse_toml_file(const std::string &path);
/** Parse TOML text (tests); throws ConfigError. */
toml::table parse_toml_string(const std::string &text);

class TomlTable {
  public:
    /** `root` must outlive this reader. A missing table reads as empty (defaults). */
    TomlTable(const toml::table &root, const std::string &name);

    /** Read a number into *v (unchanged if absent); refuse outside [lo, hi]. */
    void number(const char *key, double *v, double lo, double hi);
    /** Read an integer into *v (unchanged if absent); refuse outside [lo, hi]. */
    void integer(const char *key, int64_t *v, int64_t lo, int64_t hi);
    void boolean(const char *key, bool *v);
    void string(const char *key, std::string *v);
    /** Raw node of a key for structured values (arrays, sub-tables); marks the
     *  key read. nullptr if absent. */
    const toml::node *node(const char *key);
    /** Throw ConfigError naming "[table] key: why". */
    [[noreturn]] void error(const char *key, const std::string &why) const { fail(key, why); }
    /** Throw if the table has a key that was never read. */
    void finish() const;

  private:
    const toml::table *table_ = nullptr;
    std::string name_;
    std::set<std::string> seen_;
    [[noreturn]] void fail(const char *key, const std::string &why) const;
};

} // namespace cov

#endif // COV_COMMON_TOML_TABLE_HPP
