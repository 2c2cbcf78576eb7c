#pragma once
// Include this first in every test that uses LibTorch: torch pulls in glog, whose CHECK
// macros would silently replace doctest's (a failed glog CHECK aborts instead of being
// reported, and passing ones are not counted). We drop glog's and include doctest after.
#include <torch/torch.h>

#undef CHECK
#undef CHECK_EQ
#undef CHECK_NE
#undef CHECK_LE
#undef CHECK_LT
#undef CHECK_GE
#undef CHECK_GT
#undef CHECK_NOTNULL
#ifdef DOCTEST_LIBRARY_INCLUDED
#error "include tests/torch_doctest.h before doctest.h"
#endif
#include <doctest/doctest.h>
