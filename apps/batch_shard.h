// dmoc batch --shard i/n: the part of a manifest one task of a scheduler's job array runs
// (docs/batches.md). Job k (1-based, manifest order) belongs to shard (k - 1) mod n: the
// partition depends on the manifest alone (not on the machine, the time or the problems'
// contents), every job is in exactly one shard, and neighbouring jobs of a grid, which tend to
// cost alike, go to different shards.
#pragma once

#include <string>

#include "apps/batch_manifest.h"

namespace apps {

struct BatchShard {
  int index = 0;  // i, 0 <= i < n
  int count = 1;  // n >= 1; 1 is the whole manifest
  bool Contains(const BatchJob& job) const { return (job.id - 1) % count == index; }
  // "i/n", or empty for the whole manifest (n = 1).
  std::string Text() const;
};

// "i/n" with integers 0 <= i < n; empty text is the whole manifest. Throws
// common::InputError("--shard", ...) otherwise.
BatchShard ParseShard(const std::string& text);

}  // namespace apps
