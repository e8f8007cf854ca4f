#include "chiaro/core/batch.h"

#include <stdexcept>

namespace chiaro {

std::string exceptionMessage(std::exception_ptr e) {
    try {
        if (e) std::rethrow_exception(e);
    } catch (const std::exception& x) {
        return x.what();
    } catch (...) {
    }
    return "unknown error";
}

} // namespace chiaro
