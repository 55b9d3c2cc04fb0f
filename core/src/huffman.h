#pragma once

#include <cstdint>
#include <vector>

namespace radcam {

// Huffman code lengths for the counts `freq` (0: the symbol is not used), none longer than
// max_bits, as a complete code (a lone used symbol is paired with an unused one): PNG's deflate
// blocks (png.cc). Here for its test.
std::vector<uint8_t> LimitedHuffmanLengths(std::vector<uint64_t> freq, int max_bits);

}  // namespace radcam
