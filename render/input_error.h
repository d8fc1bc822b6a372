// Bad input from the user (missing or corrupt files, impossible options). The command line
// turns it into a message and exit status 2; anything else is a failure of the program.
#pragma once
#include <stdexcept>

namespace perigran::render {

class InputError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

} // namespace perigran::render
