// A run's table as NetCDF-4 (CF-1.8): the time coordinate (t_s, "seconds since" the epoch), one
// variable per numeric column over (time, spacecraft, <row>) as the CSV's rows are (<row>: panel,
// face or string; srp and power_budget have one row per spacecraft), the text columns as names over
// (spacecraft, <row>). Deflated and chunked by time; filled a chunk of steps at a time from the
// complete partial CSV, so a year never sits in memory. The values are the CSV's (read_number
// reads each printed field back to the double that printed as it); an empty field is the fill
// value, NaN.

#include "internal/table_output.hpp"
#include "umbra/model/error.hpp"
#include "umbra/version.hpp"

#include <netcdf.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <string_view>

namespace umbra::internal {

namespace {

// The netCDF library's handle, closed on every path; a call's error is an OutputError naming the file.
class NcFile {
 public:
  explicit NcFile(const std::filesystem::path& path) : path_(path) {
    check(nc_create(path.c_str(), NC_NETCDF4 | NC_CLOBBER, &id_), "cannot create");
    open_ = true;
  }
  ~NcFile() {
    if (open_) nc_close(id_);
  }
  NcFile(const NcFile&) = delete;
  NcFile& operator=(const NcFile&) = delete;

  int id() const { return id_; }
  void check(int status, const char* what) const {
    if (status != NC_NOERR) throw OutputError(path_.string() + ": " + what + ": " + nc_strerror(status));
  }
  void text(int var, const char* name, const std::string& value) const {
    check(nc_put_att_text(id_, var, name, value.size(), value.c_str()), "cannot write an attribute");
  }
  void close() {
    open_ = false;
    check(nc_close(id_), "cannot write");
  }

 private:
  std::filesystem::path path_;
  int id_ = -1;
  bool open_ = false;
};

// The dimension a table's rows of one step of one spacecraft run over.
const char* row_dimension(RowFile file) {
  switch (file) {
    case RowFile::series: return "panel";
    case RowFile::faces: return "face";
    case RowFile::strings: return "string";
    case RowFile::srp:
    case RowFile::power_budget: return nullptr;  // one row per spacecraft
  }
  UMBRA_CHECK(false);
}

void split(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  for (size_t begin = 0;;) {
    const size_t end = std::min(line.find(',', begin), line.size());
    fields.push_back(line.substr(begin, end - begin));
    if (end == line.size()) break;
    begin = end + 1;
  }
}

constexpr size_t kChunkValues = 65536;  // doubles per variable per chunk: 512 KiB

}  // namespace

void write_netcdf_table(const Scenario& scenario, const TableLayout& layout, const std::filesystem::path& from,
                        const std::filesystem::path& to, const std::vector<size_t>& kept) {
  const std::vector<ColumnInfo> columns = columns_of(layout.file, scenario);
  const size_t steps = static_cast<size_t>(scenario.step_count());
  const size_t crafts = scenario.spacecraft.size();
  const char* row_dim = row_dimension(layout.file);
  // A dimension of length 0 would be an unlimited one: a table without rows keeps one, all fill.
  const size_t items = row_dim ? std::max<size_t>(1, *std::max_element(layout.rows.begin(), layout.rows.end())) : 1;

  std::ifstream in(from, std::ios::binary);
  if (!in) throw OutputError(from.string() + ": cannot read the run's rows back");
  std::string line;
  std::getline(in, line);  // the header, which RunFiles checked

  NcFile nc(to);
  const int id = nc.id();
  int dims[3];
  nc.check(nc_def_dim(id, "time", steps, &dims[0]), "cannot define time");
  nc.check(nc_def_dim(id, "spacecraft", crafts, &dims[1]), "cannot define spacecraft");
  if (row_dim) nc.check(nc_def_dim(id, row_dim, items, &dims[2]), "cannot define a dimension");
  const int rank = row_dim ? 3 : 2;
  const size_t chunk_steps = std::clamp<size_t>(kChunkValues / (crafts * items), 1, steps);

  nc.text(NC_GLOBAL, "Conventions", "CF-1.8");
  nc.text(NC_GLOBAL, "title", std::string(file_name(layout.file)) + " of scenario '" + scenario.name + "'");
  nc.text(NC_GLOBAL, "source", std::string("umbra ") + UMBRA_VERSION);

  int time_var = -1;
  nc.check(nc_def_var(id, "time", NC_DOUBLE, 1, dims, &time_var), "cannot define time");
  nc.text(time_var, "standard_name", "time");
  nc.text(time_var, "axis", "T");
  if (scenario.epoch) {
    nc.text(time_var, "long_name", "time of the step");
    nc.text(time_var, "units", "seconds since " + scenario.epoch->iso8601_utc(3));
    nc.text(time_var, "calendar", "standard");
  } else {  // a fixed Sun has no time: seconds from the run's start
    nc.text(time_var, "long_name", "seconds since the run's start (a fixed Sun: no epoch)");
    nc.text(time_var, "units", "s");
  }
  int craft_var = -1;
  nc.check(nc_def_var(id, "spacecraft", NC_STRING, 1, &dims[1], &craft_var), "cannot define spacecraft");
  nc.text(craft_var, "long_name", "spacecraft name");

  // Per kept column: its variable, and whether it is a name (text) or a number.
  struct Variable {
    size_t column;
    int var;
    bool text;
  };
  std::vector<Variable> vars;
  const double fill = std::numeric_limits<double>::quiet_NaN();
  for (size_t c : kept) {
    const ColumnInfo& info = columns[c];
    if (info.name == "time_utc" || info.name == "t_s" || info.name == "spacecraft") continue;  // the coordinates
    Variable v{c, -1, is_text(info.format)};
    if (v.text) {
      // "<column>_name": a variable may not share a dimension's name unless it is that dimension's coordinate.
      const std::string name = info.name + "_name";
      nc.check(nc_def_var(id, name.c_str(), NC_STRING, rank - 1, &dims[1], &v.var), "cannot define a variable");
      nc.text(v.var, "long_name", info.name + " name");
    } else {
      nc.check(nc_def_var(id, info.name.c_str(), NC_DOUBLE, rank, dims, &v.var), "cannot define a variable");
      const size_t chunks[3] = {chunk_steps, crafts, items};
      nc.check(nc_def_var_chunking(id, v.var, NC_CHUNKED, chunks), "cannot chunk a variable");
      nc.check(nc_def_var_deflate(id, v.var, 1, 1, 1), "cannot compress a variable");
      nc.check(nc_def_var_fill(id, v.var, NC_FILL, &fill), "cannot set a fill value");
      // Each chunk is written whole, once: a cache of one chunk, not HDF5's default per variable
      // (16 MB each, which doubled a year run's memory).
      nc.check(nc_set_var_chunk_cache(id, v.var, chunk_steps * crafts * items * sizeof(double), 1, 1.0f),
               "cannot size the chunk cache");
      const ColumnUnit unit = column_unit(info.name);
      nc.text(v.var, "units", unit.units);
      nc.text(v.var, "long_name", unit.long_name);
    }
    vars.push_back(v);
  }
  nc.check(nc_enddef(id), "cannot write the definitions");

  std::vector<const char*> names;
  for (const SpacecraftConfig& sc : scenario.spacecraft) names.push_back(sc.name.c_str());
  const size_t all[1] = {crafts}, origin[2] = {0, 0};
  nc.check(nc_put_vara_string(id, craft_var, origin, all, names.data()), "cannot write spacecraft");

  // The text of the first step's rows names every (spacecraft, row).
  std::vector<std::vector<std::string>> labels(vars.size(), std::vector<std::string>(crafts * items));
  std::vector<std::vector<double>> values(vars.size());
  std::vector<double> times;
  std::vector<std::string_view> fields;
  size_t number = 1;
  for (size_t first = 0; first < steps; first += chunk_steps) {
    const size_t n = std::min(chunk_steps, steps - first);
    for (size_t v = 0; v < vars.size(); ++v) {
      if (!vars[v].text) values[v].assign(n * crafts * items, fill);
    }
    times.assign(n, 0.0);
    for (size_t k = 0; k < n; ++k) {
      for (size_t sc = 0; sc < crafts; ++sc) {
        for (size_t i = 0; i < layout.rows[sc]; ++i) {
          ++number;
          if (!std::getline(in, line)) throw InputError(from.string(), "line " + std::to_string(number), "missing row");
          split(line, fields);
          if (fields.size() != columns.size())
            throw InputError(from.string(), "line " + std::to_string(number), "not a row of this file");
          times[k] = read_number(fields[1]);  // t_s, every table's second column
          for (size_t v = 0; v < vars.size(); ++v) {
            const std::string_view f = fields[vars[v].column];
            if (vars[v].text) {
              if (first == 0 && k == 0) labels[v][sc * items + i] = std::string(f);
            } else if (!f.empty()) {
              values[v][(k * crafts + sc) * items + i] = read_number(f);
            }
          }
        }
      }
    }
    const size_t start[3] = {first, 0, 0}, count[3] = {n, crafts, items};
    nc.check(nc_put_vara_double(id, time_var, start, count, times.data()), "cannot write time");
    for (size_t v = 0; v < vars.size(); ++v) {
      if (!vars[v].text) nc.check(nc_put_vara_double(id, vars[v].var, start, count, values[v].data()), "cannot write");
    }
  }
  for (size_t v = 0; v < vars.size(); ++v) {
    if (!vars[v].text) continue;
    std::vector<const char*> text;
    for (const std::string& s : labels[v]) text.push_back(s.c_str());
    const size_t count[2] = {crafts, items};
    nc.check(nc_put_vara_string(id, vars[v].var, origin, count, text.data()), "cannot write names");
  }
  nc.close();
}

}  // namespace umbra::internal
