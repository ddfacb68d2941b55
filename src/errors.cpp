#include "meshemd/errors.h"
// The exception classes are header-only; this unit keeps one home for them in the library.
