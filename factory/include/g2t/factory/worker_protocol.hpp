#pragma once
/// @file worker_protocol.hpp
/// The byte protocol between the factory and its solver processes: one request (an OCP and its options)
/// in, one result out, each framed as magic, payload length, payload. Both ends are the same binary, so
/// numbers travel in native byte order; a version field guards against mixing builds.

#include <cstdint>
#include <string>
#include <vector>

#include "g2t/factory/ocp/ocp.hpp"

namespace g2t::factory {

struct SolveRequest {
  ocp::OcpSpec spec;
  ocp::OcpOptions options;
};

std::vector<uint8_t> encode(const SolveRequest& request);
SolveRequest decodeRequest(const std::vector<uint8_t>& bytes);  ///< throws std::runtime_error
std::vector<uint8_t> encode(const ocp::OcpResult& result);
ocp::OcpResult decodeResult(const std::vector<uint8_t>& bytes);  ///< throws std::runtime_error

/// Framing on file descriptors. writeFrame returns false on a broken pipe. readFrame returns false on a
/// clean end of file before a frame starts and throws std::runtime_error on a torn or foreign frame.
bool writeFrame(int fd, const std::vector<uint8_t>& payload);
bool readFrame(int fd, std::vector<uint8_t>& payload);

/// The worker's loop: read requests from in_fd, solve each, write results to out_fd, until end of file.
/// Returns the process exit code.
int runWorker(int in_fd, int out_fd);

}  // namespace g2t::factory
