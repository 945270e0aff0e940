#pragma once
/// @file
/// Joins a job of several processes on PyTorch's distributed runtime: c10d's TCPStore (hosted by
/// rank 0 at the master address) for the rendezvous and the heartbeats, and a Gloo process group
/// (TCP) for the collectives. See docs/scale.md.

#include <memory>

#include "opapack/core/distributed.hpp"

namespace opapack::learning {

/// Joins the job `config` describes and returns its communicator, once every rank has joined.
/// Every rank beats into the store each second; a rank that has not beaten for
/// config.peer_timeout_s (killed, crashed or hung), or the loss of the master, makes the
/// communicator's calls throw Error(kUnavailable) naming that rank. Destroying the communicator
/// ends the job for this rank: it waits (at most the peer timeout) until every rank has ended,
/// so that the master's store outlives the others' last use of it.
/// @throws Error(kUsage) for a bad config; Error(kUnavailable) naming the master address when
/// the store cannot be hosted or reached, or the other ranks do not join within the timeout.
std::unique_ptr<Communicator> join_job(const DistConfig& config);

}  // namespace opapack::learning
