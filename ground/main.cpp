// tunnelfly-ground: the operator's ground station. Subscribes to the vehicle over DDS, serves the
// dashboard and a WebSocket on 127.0.0.1:8080 (by default), relays operator commands and acks.
#include <pthread.h>
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>

#include "common/cli/cli_number_option.h"
#include "common/params/param_set.h"
#include "ground/ground_station.h"

#ifndef TUNNELFLY_WEB_ROOT
#define TUNNELFLY_WEB_ROOT ""
#endif

namespace {

using tunnelfly::ground::GroundStation;
using tunnelfly::ground::GroundStationConfig;

constexpr int kExitBadInput = 2;       // the command line, a parameter, the token file
constexpr int kExitInternalError = 3;  // anything else: a bug, or DDS, sockets, memory

// "host:port" -> (host, port); throws std::invalid_argument naming the input.
void parse_http(const std::string& text, GroundStationConfig* config) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    throw std::invalid_argument("--http '" + text + "' must be host:port, e.g. 127.0.0.1:8080");
  }
  config->web.host = text.substr(0, colon);
  config->web.port = static_cast<int>(
      tunnelfly::cli::parse_whole_number(text.substr(colon + 1), "--http port", 1, 65535));
}

std::string read_token_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("--token-file '" + path + "' cannot be read");
  std::string token;
  std::getline(in, token);
  while (!token.empty() && (token.back() == '\r' || token.back() == ' ')) token.pop_back();
  if (token.size() < 16) {
    throw std::invalid_argument("--token-file '" + path + "': token has " +
                                std::to_string(token.size()) + " characters, at least 16 needed");
  }
  return token;
}

int run(int argc, char** argv) {
  CLI::App app{"tunnelfly ground station: dashboard, telemetry and operator commands"};
  GroundStationConfig config;
  tunnelfly::ParamSet params;
  tunnelfly::ground::declare_params(params, config.station);

  std::string http = "127.0.0.1:8080";
  std::string token_file;
  std::vector<std::string> overrides;
  std::string params_file;
  bool help_params = false;
  config.web.document_root = TUNNELFLY_WEB_ROOT;
  app.add_option("--http", http, "Listening address host:port (loopback unless --bind-any)");
  app.add_option("--vehicle-id", config.station.vehicle_id, "Vehicle to show and command");
  app.add_option("--token-file", token_file, "Read the command token from this file");
  app.add_flag("--bind-any", config.web.bind_any, "Allow a non-loopback --http host");
  app.add_option("--web-root", config.web.document_root, "Dashboard files (default: build tree)");
  tunnelfly::cli::add_whole_option(app, "--domain", config.domain_id, "DDS domain id", 0, 230);
  app.add_option("--params", params_file, "YAML file of ground.* parameters");
  app.add_option("--param", overrides, "Override one parameter: key=value");
  app.add_flag("--help-params", help_params, "List the parameters and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;  // bad input is exit status 2, as in the other tools
  }

  if (help_params) {
    std::cout << params.help_table();
    return 0;
  }
  if (!params_file.empty()) params.apply_yaml_file(params_file);
  for (const std::string& o : overrides) params.apply_override(o);
  parse_http(http, &config);
  if (!token_file.empty()) config.token = read_token_file(token_file);

  // Signals go to a dedicated thread that stops the station cleanly.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  GroundStation station(config);
  std::printf("tunnelfly-ground: vehicle %s, dashboard http://%s:%d/?token=%s\n",
              config.station.vehicle_id.c_str(), config.web.host.c_str(), config.web.port,
              station.token().c_str());
  std::fflush(stdout);

  std::thread waiter([&] {
    int sig = 0;
    sigwait(&signals, &sig);
    station.stop();
  });
  station.run();
  pthread_kill(waiter.native_handle(), SIGTERM);
  waiter.join();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::invalid_argument& e) {  // every input check throws this, naming the input
    std::fprintf(stderr, "tunnelfly-ground: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tunnelfly-ground: internal error: %s\n", e.what());
    return kExitInternalError;
  }
}
