#pragma once
/// The InputError a call throws, for tests of error messages.

#include <gtest/gtest.h>

#include "mlt/core/error.h"

namespace mlt::test {

/// The InputError that `f()` throws; a test failure (and an empty error) if none.
template <typename F>
InputError InputErrorOf(F&& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e;
    }
    ADD_FAILURE() << "no InputError";
    return InputError("", "", "");
}

}  // namespace mlt::test
