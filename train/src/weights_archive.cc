#include "weights_archive.h"

#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "radcam/core/error.h"

namespace radcam::train {
namespace {

using Bytes = std::vector<unsigned char>;

std::string Hex(unsigned char byte) {
  const char* digits = "0123456789abcdef";
  return {digits[byte >> 4], digits[byte & 15]};
}

std::uint64_t Le(const Bytes& b, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | b[at + static_cast<std::size_t>(i)];
  return v;
}

// The bytes an argument of each length-prefixed pickle opcode states it holds: its prefix's
// width, 0 if the opcode has none. FRAME (0x95) states the length of the opcodes that follow.
int LengthPrefix(unsigned char op) {
  switch (op) {
    case 'U':   // SHORT_BINSTRING
    case 'C':   // SHORT_BINBYTES
    case 0x8c:  // SHORT_BINUNICODE
    case 0x8a:  // LONG1
      return 1;
    case 'T':   // BINSTRING
    case 'X':   // BINUNICODE
    case 'B':   // BINBYTES
    case 0x8b:  // LONG4
      return 4;
    case 0x8d:  // BINUNICODE8
    case 0x8e:  // BINBYTES8
    case 0x96:  // BYTEARRAY8
    case 0x95:  // FRAME
      return 8;
    default:
      return 0;
  }
}

// Fixed argument widths of the other opcodes; -1: one newline-terminated line per argument
// (the count in *lines); -2: an opcode this scan does not know (libtorch decides).
int FixedArgument(unsigned char op, int* lines) {
  *lines = 0;
  switch (op) {
    case 'K':
    case 'q':
    case 'h':
    case 0x80:
    case 0x82:
      return 1;
    case 'M':
    case 0x83:
      return 2;
    case 'J':
    case 'r':
    case 'j':
    case 0x84:
      return 4;
    case 'G':
      return 8;
    case 'c':
    case 'i':
      *lines = 2;
      return -1;
    case 'I':
    case 'L':
    case 'F':
    case 'S':
    case 'V':
    case 'P':
    case 'p':
    case 'g':
      *lines = 1;
      return -1;
    case '(':
    case '.':
    case '0':
    case '1':
    case '2':
    case 'N':
    case 'R':
    case 'b':
    case 'a':
    case 'e':
    case 's':
    case 'u':
    case 't':
    case 'l':
    case 'd':
    case ']':
    case '}':
    case ')':
    case 'o':
    case 'Q':
    case 0x81:
    case 0x85:
    case 0x86:
    case 0x87:
    case 0x88:
    case 0x89:
    case 0x8f:
    case 0x90:
    case 0x91:
    case 0x92:
    case 0x93:
    case 0x94:
    case 0x97:
    case 0x98:
      return 0;
    default:
      return -2;
  }
}

void CheckPickle(const std::string& path, const std::string& record, const Bytes& b,
                 std::size_t begin, std::size_t end) {
  std::size_t at = begin;
  while (at < end) {
    const unsigned char op = b[at];
    const std::size_t op_at = at++;
    if (op == '.') return;  // STOP
    if (const int prefix = LengthPrefix(op); prefix > 0) {
      if (end - at < static_cast<std::size_t>(prefix)) return;  // truncated: libtorch says so
      std::uint64_t length = Le(b, at, prefix);
      if ((op == 'T' || op == 0x8b) && (length >> 31)) length = ~std::uint64_t{0};  // negative
      at += static_cast<std::size_t>(prefix);
      if (length > end - at) {
        throw Error(path + ": corrupt or not a radcam checkpoint (record '" + record +
                    "': the pickle opcode 0x" + Hex(op) + " at byte " +
                    std::to_string(op_at - begin) + " states " + std::to_string(length) +
                    " bytes, the record holds " + std::to_string(end - at) + " after it)");
      }
      if (op != 0x95) at += static_cast<std::size_t>(length);  // a frame's bytes are opcodes
      continue;
    }
    int lines = 0;
    const int fixed = FixedArgument(op, &lines);
    if (fixed == -2) return;
    if (fixed >= 0) {
      if (end - at < static_cast<std::size_t>(fixed)) return;
      at += static_cast<std::size_t>(fixed);
      continue;
    }
    for (int l = 0; l < lines; ++l) {
      while (at < end && b[at] != '\n') ++at;
      if (at == end) return;
      ++at;
    }
  }
}

}  // namespace

void CheckWeightsArchive(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return;  // the loader names a missing file
  const Bytes b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t n = b.size();
  auto fail = [&](const std::string& what) {
    throw Error(path + ": corrupt or not a radcam checkpoint (" + what + ")");
  };
  // The end of central directory record: 22 bytes and a comment of at most 65,535.
  if (n < 22) return;
  std::size_t eocd = n - 22;
  const std::size_t lowest = n > 22 + 65535 ? n - 22 - 65535 : 0;
  while (Le(b, eocd, 4) != 0x06054b50) {
    if (eocd == lowest) return;  // not a zip archive: libtorch says so
    --eocd;
  }
  const std::uint64_t entries = Le(b, eocd + 10, 2);
  const std::uint64_t cd_size = Le(b, eocd + 12, 4), cd_offset = Le(b, eocd + 16, 4);
  if (entries == 0xffff || cd_size == 0xffffffff || cd_offset == 0xffffffff)
    fail("a zip64 directory: larger than any radcam weight file");
  if (cd_offset > eocd || cd_size > eocd - cd_offset)
    fail("the zip directory states " + std::to_string(cd_size) + " bytes at byte " +
         std::to_string(cd_offset) + ", past its end at byte " + std::to_string(eocd));
  std::size_t at = cd_offset;
  const std::size_t cd_end = cd_offset + cd_size;
  for (std::uint64_t e = 0; e < entries; ++e) {
    if (cd_end - at < 46 || Le(b, at, 4) != 0x02014b50) return;  // libtorch says so
    const std::uint64_t method = Le(b, at + 10, 2);
    const std::uint64_t packed = Le(b, at + 20, 4), size = Le(b, at + 24, 4);
    const std::size_t name_length = Le(b, at + 28, 2);
    const std::size_t skip = name_length + Le(b, at + 30, 2) + Le(b, at + 32, 2);
    const std::uint64_t local = Le(b, at + 42, 4);
    if (cd_end - at - 46 < skip) return;
    const std::string name(b.begin() + static_cast<std::ptrdiff_t>(at + 46),
                           b.begin() + static_cast<std::ptrdiff_t>(at + 46 + name_length));
    at += 46 + skip;
    const std::string entry = "record '" + name + "'";
    const bool pickle = name.size() >= 3 && name.compare(name.size() - 3, 3, "pkl") == 0;
    if (method == 0) {
      if (size != packed)
        fail(entry + " states " + std::to_string(size) + " bytes stored in " +
             std::to_string(packed));
    } else if (method == 8 && !pickle) {
      // libtorch deflates the TorchScript code (a few kB in radcam's files) and allocates its
      // stated size before it inflates: deflate expands at most 1032-fold.
      constexpr std::uint64_t kMaxCodeBytes = 16 << 20;
      if (size > 1032 * packed || size > kMaxCodeBytes)
        fail(entry + " states " + std::to_string(size) + " bytes deflated into " +
             std::to_string(packed) +
             (size > kMaxCodeBytes ? " (radcam's code records hold < 16 MB)"
                                   : " (deflate expands at most 1032-fold)"));
    } else {
      fail(entry + " is compressed (zip method " + std::to_string(method) + "); libtorch stores " +
           (pickle ? "its pickles" : "its tensors") + " uncompressed");
    }
    if (local > n || n - local < 30 || Le(b, local, 4) != 0x04034b50)
      fail(entry + ": no record header at byte " + std::to_string(local));
    const std::uint64_t data = local + 30 + Le(b, local + 26, 2) + Le(b, local + 28, 2);
    if (data > n || packed > n - data)
      fail(entry + " states " + std::to_string(packed) + " bytes at byte " + std::to_string(data) +
           ", past the file's end at byte " + std::to_string(n));
    if (pickle)
      CheckPickle(path, name, b, static_cast<std::size_t>(data),
                  static_cast<std::size_t>(data + size));
  }
}

}  // namespace radcam::train
