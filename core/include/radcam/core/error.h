#pragma once

#include <stdexcept>

namespace radcam {

// The one exception radcam throws for bad input or a failed operation. Its message is written
// for the user: it names the file, field or value that is wrong.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace radcam
