// The identity of the code this dmoc was built from (cmake/build_identity.cmake, regenerated at
// every build): 16 hex digits that change with any change of the sources compiled into dmoc or
// of the compiler, build type and flags, and are the same for the same sources and
// configuration. A batch row records it with the version, so a re-run reruns the jobs that
// another build finished even when the project version did not change.
#pragma once

namespace apps {

const char* BuildIdentity();

}  // namespace apps
