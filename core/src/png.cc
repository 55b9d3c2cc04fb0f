#include "radcam/core/png.h"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

#include "huffman.h"
#include "radcam/core/error.h"
#include "radcam/core/target_clones.h"

// PNG (ISO/IEC 15948) over a zlib stream (RFC 1950) of deflate blocks (RFC 1951) that use
// literals only: each block a dynamic Huffman code of the 256 byte values and the end of block.
namespace radcam {
namespace {

constexpr int kEndOfBlock = 256;
constexpr int kLiteralSymbols = 257;   // the bytes and the end of block: HLIT = 0
constexpr int kMaxLiteralBits = 15;    // deflate's limit for a literal code
constexpr int kMaxCodeLengthBits = 7;  // and for the code that codes the code lengths
constexpr int kBlockBytes = 1 << 16;   // rows per block: about this many filtered bytes
// The order in which a dynamic block header gives the code-length code's lengths (RFC 1951 3.2.7).
constexpr std::array<int, 19> kCodeLengthOrder = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                                  11, 4,  12, 3, 13, 2, 14, 1, 15};

// Deflate's canonical codes for `lengths`, bit-reversed: the writer sends bits from the lowest.
std::vector<uint16_t> CanonicalCodes(const std::vector<uint8_t>& lengths) {
  std::array<int, kMaxLiteralBits + 1> count{};
  for (uint8_t l : lengths) {
    if (l > 0) ++count[l];
  }
  std::array<int, kMaxLiteralBits + 1> next{};
  int code = 0;
  for (int bits = 1; bits <= kMaxLiteralBits; ++bits) {
    code = (code + count[bits - 1]) << 1;
    next[bits] = code;
  }
  std::vector<uint16_t> codes(lengths.size(), 0);
  for (std::size_t s = 0; s < lengths.size(); ++s) {
    const int l = lengths[s];
    if (l == 0) continue;
    int c = next[l]++, reversed = 0;
    for (int i = 0; i < l; ++i, c >>= 1) reversed = (reversed << 1) | (c & 1);
    codes[s] = static_cast<uint16_t>(reversed);
  }
  return codes;
}

// Bits from the lowest into bytes, as deflate packs them, at the end of `out`; the caller
// reserves the room for what it puts (Reserve: no more than that is zeroed, within the capacity
// EncodePng gives `out` once) and ends with Finish.
class BitWriter {
 public:
  explicit BitWriter(std::string* out) : out_(out), pos_(out->size()) {}
  void Reserve(std::size_t bytes) {
    if (pos_ + bytes + 8 > out_->size()) out_->resize(pos_ + bytes + 8);
  }
  // n <= 31 bits, and no more than 32 since the last Flush.
  void Put(uint32_t bits, int n) {
    buffer_ |= static_cast<uint64_t>(bits) << count_;
    count_ += n;
  }
  void Flush() {
    while (count_ >= 8) {
      (*out_)[pos_++] = static_cast<char>(buffer_);
      buffer_ >>= 8;
      count_ -= 8;
    }
  }
  void FlushWords() {  // the hot loop's: whole 32-bit words only
    if (count_ >= 32) {
      char* p = out_->data() + pos_;
      p[0] = static_cast<char>(buffer_);
      p[1] = static_cast<char>(buffer_ >> 8);
      p[2] = static_cast<char>(buffer_ >> 16);
      p[3] = static_cast<char>(buffer_ >> 24);
      pos_ += 4;
      buffer_ >>= 32;
      count_ -= 32;
    }
  }
  void AlignToByte() {
    Flush();
    if (count_ > 0) {
      (*out_)[pos_++] = static_cast<char>(buffer_);
      buffer_ = 0;
      count_ = 0;
    }
  }
  void Finish() {
    AlignToByte();
    out_->resize(pos_);
  }

 private:
  std::string* out_;
  std::size_t pos_;
  uint64_t buffer_ = 0;
  int count_ = 0;
};

// One dynamic-Huffman deflate block of literals: its header (the code lengths sent as they are,
// without deflate's run-length symbols: ~150 bytes against a block's ~40 KB), the bytes, the end.
void DeflateBlock(const uint8_t* data, std::size_t n, bool last, BitWriter* w) {
  std::vector<uint64_t> freq(kLiteralSymbols, 0);
  std::array<std::array<uint32_t, 256>, 4> part{};  // four counts: no chain through one counter
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    ++part[0][data[i]];
    ++part[1][data[i + 1]];
    ++part[2][data[i + 2]];
    ++part[3][data[i + 3]];
  }
  for (; i < n; ++i) ++part[0][data[i]];
  for (int s = 0; s < 256; ++s)
    freq[s] = uint64_t{part[0][s]} + part[1][s] + part[2][s] + part[3][s];
  freq[kEndOfBlock] = 1;
  const std::vector<uint8_t> lengths = LimitedHuffmanLengths(freq, kMaxLiteralBits);
  const std::vector<uint16_t> codes = CanonicalCodes(lengths);
  // The code lengths of the literals, then of two distance codes (1 bit each, never used: some
  // inflaters want at least one distance code, and a complete one).
  std::vector<uint8_t> all_lengths(lengths);
  all_lengths.push_back(1);
  all_lengths.push_back(1);
  std::vector<uint64_t> length_freq(19, 0);
  for (uint8_t l : all_lengths) ++length_freq[l];
  const std::vector<uint8_t> length_lengths =
      LimitedHuffmanLengths(length_freq, kMaxCodeLengthBits);
  const std::vector<uint16_t> length_codes = CanonicalCodes(length_lengths);
  int sent = 19;
  while (sent > 4 && length_lengths[kCodeLengthOrder[sent - 1]] == 0) --sent;

  w->Reserve(512 + n * kMaxLiteralBits / 8);
  w->Put(last ? 1 : 0, 1);
  w->Put(2, 2);  // dynamic Huffman codes
  w->Put(kLiteralSymbols - 257, 5);
  w->Put(2 - 1, 5);
  w->Put(sent - 4, 4);
  w->Flush();
  for (int k = 0; k < sent; ++k) {
    w->Put(length_lengths[kCodeLengthOrder[k]], 3);
    w->Flush();
  }
  for (uint8_t l : all_lengths) {
    w->Put(length_codes[l], length_lengths[l]);
    w->Flush();
  }
  std::array<uint32_t, 256> table;  // code | length << 16
  for (int s = 0; s < 256; ++s) table[s] = codes[s] | uint32_t{lengths[s]} << 16;
  i = 0;
  for (; i + 2 <= n; i += 2) {  // two codes of at most 15 bits each between flushes
    const uint32_t a = table[data[i]], b = table[data[i + 1]];
    w->Put(a & 0xffff, a >> 16);
    w->Put(b & 0xffff, b >> 16);
    w->FlushWords();
  }
  if (i < n) w->Put(table[data[i]] & 0xffff, table[data[i]] >> 16);
  w->Put(codes[kEndOfBlock], lengths[kEndOfBlock]);
  w->Flush();
}

// A residual byte read as signed; 16-bit, so that the row loops vectorise on twice the lanes.
inline uint16_t Magnitude(int16_t residual) {
  const int16_t r = static_cast<int16_t>(residual & 0xff);
  return static_cast<uint16_t>(r < 128 ? r : 256 - r);
}

inline int16_t Paeth(int16_t a, int16_t b, int16_t c) {  // left, up, upper left
  const int16_t pa = static_cast<int16_t>(std::abs(b - c)),
                pb = static_cast<int16_t>(std::abs(a - c)),
                pc = static_cast<int16_t>(std::abs(a + b - 2 * c));
  return (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
}

// Which of PNG's five filters leaves row `cur` the smallest residuals by the sum of their
// magnitudes (libpng's choice; `prev`: the row above, zeros for the first; bpp: bytes per pixel).
// The filters work within a channel, so the rows may be in OpenCV's channel order.
RADCAM_CLONES int ChooseFilter(const uint8_t* cur, const uint8_t* prev, int n, int bpp) {
  int sum[5] = {0, 0, 0, 0, 0};
  for (int i = 0; i < bpp; ++i) {  // nothing to the left: the left and upper-left are 0
    sum[0] += Magnitude(cur[i]);
    sum[1] += Magnitude(cur[i]);
    sum[2] += Magnitude(cur[i] - prev[i]);
    sum[3] += Magnitude(cur[i] - (prev[i] >> 1));
    sum[4] += Magnitude(cur[i] - prev[i]);
  }
  // 16-bit sums over runs of 256 bytes (at most 256 * 128): twice the lanes of 32-bit ones.
  for (int start = bpp; start < n; start += 256) {
    const int end = std::min(n, start + 256);
    uint16_t none = 0, sub = 0, up = 0, avg = 0, paeth = 0;
    for (int i = start; i < end; ++i) {
      const int16_t x = cur[i], a = cur[i - bpp], b = prev[i], c = prev[i - bpp];
      none += Magnitude(x);
      sub += Magnitude(x - a);
      up += Magnitude(x - b);
      avg += Magnitude(x - ((a + b) >> 1));
      paeth += Magnitude(x - Paeth(a, b, c));
    }
    sum[0] += none;
    sum[1] += sub;
    sum[2] += up;
    sum[3] += avg;
    sum[4] += paeth;
  }
  int best = 0;
  for (int f = 1; f < 5; ++f) {
    if (sum[f] < sum[best]) best = f;
  }
  return best;
}

// Row `cur` filtered by `filter` into `out`.
RADCAM_CLONES void FilterRow(int filter, const uint8_t* cur, const uint8_t* prev, int n, int bpp,
                             uint8_t* out) {
  for (int i = 0; i < bpp; ++i) {  // nothing to the left: the left and upper-left are 0
    const int b = prev[i];
    const int predictor = filter == 2 || filter == 4 ? b : (filter == 3 ? b >> 1 : 0);
    out[i] = static_cast<uint8_t>(cur[i] - predictor);
  }
  switch (filter) {
    case 0:
      std::memcpy(out + bpp, cur + bpp, n - bpp);
      break;
    case 1:
      for (int i = bpp; i < n; ++i) out[i] = static_cast<uint8_t>(cur[i] - cur[i - bpp]);
      break;
    case 2:
      for (int i = bpp; i < n; ++i) out[i] = static_cast<uint8_t>(cur[i] - prev[i]);
      break;
    case 3:
      for (int i = bpp; i < n; ++i) {
        out[i] = static_cast<uint8_t>(cur[i] - ((cur[i - bpp] + prev[i]) >> 1));
      }
      break;
    default:
      for (int i = bpp; i < n; ++i) {
        out[i] = static_cast<uint8_t>(cur[i] - Paeth(cur[i - bpp], prev[i], prev[i - bpp]));
      }
  }
}

// A row in PNG's channel order (RGB, RGBA) from OpenCV's (BGR, BGRA).
void PngOrder(const uint8_t* src, int width, int channels, uint8_t* dst) {
  if (channels == 1) {
    std::memcpy(dst, src, width);
    return;
  }
  for (int x = 0; x < width; ++x, src += channels, dst += channels) {
    dst[0] = src[2];
    dst[1] = src[1];
    dst[2] = src[0];
    if (channels == 4) dst[3] = src[3];
  }
}

void AppendBigEndian(uint32_t v, std::string* out) {
  const char bytes[4] = {static_cast<char>(v >> 24), static_cast<char>(v >> 16),
                         static_cast<char>(v >> 8), static_cast<char>(v)};
  out->append(bytes, 4);
}

void AppendChunk(const char* type, const uint8_t* data, std::size_t n, std::string* out) {
  AppendBigEndian(static_cast<uint32_t>(n), out);
  out->append(type, 4);
  out->append(reinterpret_cast<const char*>(data), n);
  uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(type), 4);
  if (n > 0) crc = crc32_z(crc, data, n);  // (a null buffer would restart the CRC)
  AppendBigEndian(static_cast<uint32_t>(crc), out);
}

}  // namespace

// Where the tree is deeper than max_bits, the counts are halved (a used symbol keeps at least 1)
// and the tree built again; on a frame that is rarely needed more than once.
std::vector<uint8_t> LimitedHuffmanLengths(std::vector<uint64_t> freq, int max_bits) {
  const int n = static_cast<int>(freq.size());
  std::vector<uint8_t> lengths(n, 0);
  for (;;) {
    std::vector<int> used;
    for (int s = 0; s < n; ++s) {
      if (freq[s] > 0) used.push_back(s);
    }
    if (used.size() < 2) {
      const int lone = used.empty() ? 0 : used[0];
      lengths[lone] = 1;
      lengths[lone == 0 ? 1 : 0] = 1;
      return lengths;
    }
    std::sort(used.begin(), used.end(),
              [&](int a, int b) { return freq[a] != freq[b] ? freq[a] < freq[b] : a < b; });
    // Two queues: the leaves in order of count, and the inner nodes, made in order of weight.
    const int m = static_cast<int>(used.size());
    std::vector<uint64_t> weight(2 * m - 1);
    std::vector<int> parent(2 * m - 1, -1);
    for (int i = 0; i < m; ++i) weight[i] = freq[used[i]];
    int leaf = 0, inner = m;
    auto take = [&](int made) {
      if (leaf < m && (inner >= made || weight[leaf] <= weight[inner])) return leaf++;
      return inner++;
    };
    for (int made = m; made < 2 * m - 1; ++made) {
      const int a = take(made);
      const int b = take(made);
      weight[made] = weight[a] + weight[b];
      parent[a] = parent[b] = made;
    }
    std::vector<int> depth(2 * m - 1, 0);  // a parent comes after its children
    for (int i = 2 * m - 3; i >= 0; --i) depth[i] = depth[parent[i]] + 1;
    if (*std::max_element(depth.begin(), depth.begin() + m) <= max_bits) {
      for (int i = 0; i < m; ++i) lengths[used[i]] = static_cast<uint8_t>(depth[i]);
      return lengths;
    }
    for (uint64_t& f : freq) f = f > 0 ? (f + 1) / 2 : 0;
  }
}

bool CanEncodePng(const cv::Mat& image) {
  const int channels = image.channels();
  return !image.empty() && image.depth() == CV_8U &&
         (channels == 1 || channels == 3 || channels == 4);
}

std::string EncodePng(const cv::Mat& image, const std::string& where) {
  if (image.empty()) throw Error(where + ": cannot encode an empty image as PNG");
  const int channels = image.channels();
  if (!CanEncodePng(image)) {
    throw Error(where + ": PNG takes 8-bit images with 1, 3 or 4 channels, not OpenCV type " +
                std::to_string(image.type()));
  }
  const int width = image.cols, height = image.rows;
  const int row_bytes = width * channels;
  const int rows_per_block = std::max(1, kBlockBytes / (row_bytes + 1));

  // The worst case reserved at once: no copies as the file grows, and pages never touched cost
  // nothing.
  const std::size_t filtered_bytes = static_cast<std::size_t>(height) * (row_bytes + 1);
  const std::size_t blocks = (height + rows_per_block - 1) / rows_per_block;
  std::string png;
  png.reserve(128 + blocks * 600 + filtered_bytes * kMaxLiteralBits / 8);
  png.append("\x89PNG\r\n\x1a\n", 8);
  std::array<uint8_t, 13> header{};
  for (int k = 0; k < 4; ++k) {
    header[k] = static_cast<uint8_t>(static_cast<uint32_t>(width) >> (24 - 8 * k));
    header[4 + k] = static_cast<uint8_t>(static_cast<uint32_t>(height) >> (24 - 8 * k));
  }
  header[8] = 8;                                            // bits per channel
  header[9] = channels == 1 ? 0 : (channels == 3 ? 2 : 6);  // grey, RGB, RGBA
  // compression 0 (deflate), filter method 0 (the five per row), no interlacing
  AppendChunk("IHDR", header.data(), header.size(), &png);

  // The IDAT chunk, its length filled in at the end.
  const std::size_t idat = png.size();
  png.append("\0\0\0\0IDAT", 8);
  BitWriter w(&png);
  w.Reserve(2);
  w.Put(0x78, 8);  // deflate, 32 KiB window
  w.Put(0x01, 8);  // no dictionary; the check bits
  w.Flush();
  std::vector<uint8_t> block(static_cast<std::size_t>(rows_per_block) * (row_bytes + 1));
  const std::vector<uint8_t> zeros(row_bytes, 0);
  std::vector<uint8_t> filtered(row_bytes);
  uLong adler = adler32(0L, Z_NULL, 0);
  for (int y0 = 0; y0 < height; y0 += rows_per_block) {
    const int rows = std::min(rows_per_block, height - y0);
    uint8_t* p = block.data();
    for (int y = y0; y < y0 + rows; ++y) {
      const uint8_t* cur = image.ptr<uint8_t>(y);
      const uint8_t* prev = y > 0 ? image.ptr<uint8_t>(y - 1) : zeros.data();
      const int f = ChooseFilter(cur, prev, row_bytes, channels);
      FilterRow(f, cur, prev, row_bytes, channels, filtered.data());
      *p++ = static_cast<uint8_t>(f);
      PngOrder(filtered.data(), width, channels, p);
      p += row_bytes;
    }
    const std::size_t n = p - block.data();
    adler = adler32_z(adler, block.data(), n);
    DeflateBlock(block.data(), n, y0 + rows >= height, &w);
  }
  w.AlignToByte();
  w.Reserve(4);
  for (int shift = 24; shift >= 0; shift -= 8) w.Put((adler >> shift) & 0xff, 8);
  w.Finish();
  const std::size_t length = png.size() - idat - 8;
  if (length > 0x7fffffffu) throw Error(where + ": the image is too large for one PNG chunk");
  for (int k = 0; k < 4; ++k) png[idat + k] = static_cast<char>(length >> (24 - 8 * k));
  const uLong crc = crc32_z(0L, reinterpret_cast<const Bytef*>(png.data() + idat + 4), length + 4);
  AppendBigEndian(static_cast<uint32_t>(crc), &png);
  AppendChunk("IEND", nullptr, 0, &png);
  return png;
}

}  // namespace radcam
