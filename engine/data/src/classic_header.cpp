#include "classic_header.hpp"

#include <algorithm>
#include <fstream>
#include <vector>

namespace atmo::data {

namespace {

// A big-endian reader over the header bytes; any overrun makes it fail.
struct Reader {
  std::vector<unsigned char> bytes;
  std::size_t at = 0;
  bool ok = true;
  bool wide = false;  // CDF-5: 8-byte counts

  std::uint64_t be(int n) {
    if (at + std::size_t(n) > bytes.size()) {
      ok = false;
      return 0;
    }
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v = (v << 8) | bytes[at++];
    return v;
  }
  std::uint64_t count() { return be(wide ? 8 : 4); }
  void skip(std::uint64_t n) {
    if (at + n > bytes.size())
      ok = false;
    else
      at += std::size_t(n);
  }
  void name() {
    const std::uint64_t n = count();
    if (n == 0 || n > 256)
      ok = false;  // NC_MAX_NAME
    else
      skip((n + 3) / 4 * 4);
  }
  // A list of n entries, each at least minBytes long, must fit in what is left.
  bool plausible(std::uint64_t n, std::uint64_t minBytes) {
    if (n > (bytes.size() - std::min(at, bytes.size())) / minBytes) ok = false;
    return ok;
  }
};

std::uint64_t typeSize(std::uint64_t type) {
  switch (type) {
    case 1:
    case 2:
    case 7:
      return 1;  // byte, char, ubyte
    case 3:
    case 8:
      return 2;  // short, ushort
    case 4:
    case 5:
    case 9:
      return 4;  // int, float, uint
    case 6:
    case 10:
    case 11:
      return 8;  // double, int64, uint64
    default:
      return 0;
  }
}

void attributes(Reader& r) {
  const std::uint64_t tag = r.be(4);
  const std::uint64_t n = r.count();
  if (tag == 0) {
    if (n != 0) r.ok = false;
    return;
  }
  if (tag != 0x0C || !r.plausible(n, 12)) {
    r.ok = false;
    return;
  }
  for (std::uint64_t i = 0; i < n && r.ok; ++i) {
    r.name();
    const std::uint64_t type = r.be(4);
    const std::uint64_t values = r.count();
    if (typeSize(type) == 0 || !r.plausible(values, typeSize(type))) return void(r.ok = false);
    r.skip((values * typeSize(type) + 3) / 4 * 4);
  }
}

}  // namespace

bool isClassicNetcdf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {0, 0, 0, 0};
  in.read(magic, 4);
  return in.gcount() == 4 && magic[0] == 'C' && magic[1] == 'D' && magic[2] == 'F' &&
         (magic[3] == 1 || magic[3] == 2 || magic[3] == 5);
}

std::optional<std::uint64_t> classicRequiredSize(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  // Headers are small; 16 MiB covers files with very many attributes. No more than the file
  // holds is allocated (a small file's open does not clear 16 MiB).
  const std::streamoff size = in ? std::streamoff(in.tellg()) : 0;
  in.seekg(0);
  std::vector<unsigned char> bytes(std::size_t(std::clamp<std::streamoff>(size, 0, 16 << 20)));
  in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()));
  bytes.resize(std::size_t(in.gcount()));
  return classicRequiredSize(std::move(bytes));
}

// Longer than a screen (86 lines): the classic header is read in its one order (magic, record
// count, dimensions, global attributes, variables), each part's lengths checked against the
// bytes left before the next is read; a parser split by part would pass the cursor around.
std::optional<std::uint64_t> classicRequiredSize(std::vector<unsigned char> header) {
  Reader r;
  r.bytes = std::move(header);
  if (r.bytes.size() < 4 || r.bytes[0] != 'C' || r.bytes[1] != 'D' || r.bytes[2] != 'F')
    return std::nullopt;
  const int version = r.bytes[3];
  if (version != 1 && version != 2 && version != 5) return std::nullopt;
  r.at = 4;
  r.wide = version == 5;
  const bool offset64 = version != 1;
  // The "streaming" count (all ones) is not read as unknown by NetCDF-C, which reports that
  // many records (4 294 967 295): the file must hold them like any other count (found by
  // tests/fuzz: a WRF reader then sized its time axis by it).
  const std::uint64_t numrecs = r.count();
  std::vector<std::uint64_t> dimLength;
  {
    const std::uint64_t tag = r.be(4);
    const std::uint64_t n = r.count();
    if ((tag != 0 && tag != 0x0A) || (tag == 0 && n != 0) || !r.plausible(n, 12))
      return std::nullopt;
    for (std::uint64_t i = 0; tag != 0 && i < n && r.ok; ++i) {
      r.name();
      dimLength.push_back(r.count());  // 0 marks the record dimension
    }
  }
  attributes(r);
  struct Var {
    std::uint64_t begin, vsize, unpadded;
    bool record;
  };
  std::vector<Var> vars;
  std::uint64_t recsize = 0;
  {
    const std::uint64_t tag = r.be(4);
    const std::uint64_t n = r.count();
    if ((tag != 0 && tag != 0x0B) || (tag == 0 && n != 0) || !r.plausible(n, 24))
      return std::nullopt;
    for (std::uint64_t i = 0; tag != 0 && i < n && r.ok; ++i) {
      r.name();
      const std::uint64_t ndims = r.count();
      if (!r.plausible(ndims, 4) || ndims > 1024) return std::nullopt;
      bool record = false;
      std::uint64_t elements = 1;
      for (std::uint64_t d = 0; d < ndims && r.ok; ++d) {
        const std::uint64_t id = r.count();
        if (id >= dimLength.size()) return std::nullopt;
        if (dimLength[id] == 0 && d == 0)
          record = true;
        else
          elements *= dimLength[id];
      }
      attributes(r);
      const std::uint64_t type = r.be(4);
      if (typeSize(type) == 0) return std::nullopt;
      const std::uint64_t vsize = r.count();
      const std::uint64_t begin = r.be(offset64 ? 8 : 4);
      // vsize is the variable's size from its dimensions (a record's, for record variables),
      // rounded up to 4 bytes; CDF-1/2 write 2³² − 1 for one that does not fit 32 bits. Any
      // other value means a dimension's length was changed under its variables: read with it,
      // the data would be drawn with the wrong stride.
      const std::uint64_t unpadded = elements * typeSize(type), padded = (unpadded + 3) / 4 * 4;
      const bool capped = !r.wide && vsize == 0xFFFFFFFFull && padded >= 0xFFFFFFFCull;
      if (vsize != padded && vsize != unpadded && !capped) return std::nullopt;
      vars.push_back({begin, vsize, unpadded, record});
      if (record) recsize += vsize;
    }
  }
  if (!r.ok) return std::nullopt;
  std::size_t recordVars = 0;
  for (const auto& v : vars) recordVars += v.record;
  std::uint64_t need = r.at;
  for (const auto& v : vars) {
    std::uint64_t end;
    if (!v.record)
      end = v.begin + v.unpadded;
    else if (numrecs == 0)
      end = v.begin;
    else {
      // With a single record variable records are not padded (the format's special case).
      const std::uint64_t stride = recordVars == 1 ? v.unpadded : recsize;
      end = v.begin + (numrecs - 1) * stride + v.unpadded;
    }
    need = std::max(need, end);
  }
  return need;
}

}  // namespace atmo::data
