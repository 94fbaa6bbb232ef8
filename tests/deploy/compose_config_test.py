"""deploy/docker-compose.yml as Debian's docker-compose 1.29 reads it.

`docker-compose config` validates the file against 1.29's schema (it refuses
a top-level name, unknown keys, bad depends_on conditions) and prints it
resolved; the resolved file (read with Debian's python3-yaml, a dependency of
docker-compose) is checked for what the demo needs: the server in every profile, the demo
only with --profile demo, after the server's health check, dialling the metrics the server serves.
  /usr/bin/python3 compose_config_test.py deploy/docker-compose.yml
"""

import os
import subprocess
import sys
import unittest

import yaml

COMPOSE_FILE = os.path.abspath(sys.argv.pop(1) if len(sys.argv) > 1 else "deploy/docker-compose.yml")


def compose(*args):
    result = subprocess.run(["docker-compose", "-f", COMPOSE_FILE, *args], capture_output=True, text=True,
                            check=False, env={**os.environ, "COMPOSE_PROJECT_NAME": "uavtrack"})
    if result.returncode != 0:
        raise AssertionError(f"docker-compose {' '.join(args)} exited {result.returncode}: {result.stderr}")
    return result.stdout


class ComposeConfigTest(unittest.TestCase):

    def test_the_file_is_valid_and_has_no_top_level_name(self):
        with open(COMPOSE_FILE, encoding="utf-8") as f:
            source = yaml.safe_load(f)
        self.assertNotIn("name", source)
        compose("config", "--quiet")

    def test_the_demo_profile_adds_a_demo_after_the_servers_health_check(self):
        # 1.29's `config --services` lists every service whatever the
        # profile: the profiles themselves say that `up` alone runs only
        # the server.
        self.assertEqual(sorted(compose("config", "--services").split()), ["demo", "server"])
        config = yaml.safe_load(compose("--profile", "demo", "config"))
        self.assertNotIn("profiles", config["services"]["server"])
        self.assertEqual(config["services"]["demo"]["profiles"], ["demo"])
        server, demo = config["services"]["server"], config["services"]["demo"]
        self.assertEqual(server["build"]["target"], "server")
        self.assertEqual(server["healthcheck"]["test"][:2], ["CMD", "/opt/uavtrack/deploy/health_check.sh"])
        self.assertTrue(server["read_only"])
        self.assertEqual(server["cap_drop"], ["ALL"])
        self.assertEqual(demo["build"]["target"], "clients")
        self.assertEqual(demo["depends_on"], {"server": {"condition": "service_healthy"}})
        self.assertEqual(demo["entrypoint"], ["/opt/uavtrack/deploy/demo.sh"])
        self.assertEqual(demo["command"][0], server["environment"]["UAVTRACK_ADVERTISE_ADDRESS"])
        # The shared volume is a named one: it takes the clients image's
        # /shared owner (10001) when first mounted, so the demo can write.
        self.assertIn("shared:/shared:rw", demo["volumes"])
        self.assertIn("shared", config["volumes"])
        self.assertTrue(any(v.endswith("/deploy/data:/data:ro") for v in demo["volumes"]), demo["volumes"])

    def test_the_demo_fetches_the_metrics_the_server_serves(self):
        # demo.sh prints GET /metrics of UAVTRACK_SERVER_METRICS at its end:
        # the server's compose name and the port of its --metrics_address
        # (entrypoint.sh maps UAVTRACK_METRICS_ADDRESS), which is also
        # published on the host's loopback.
        config = yaml.safe_load(compose("--profile", "demo", "config"))
        server, demo = config["services"]["server"], config["services"]["demo"]
        listen_host, _, port = server["environment"]["UAVTRACK_METRICS_ADDRESS"].rpartition(":")
        self.assertEqual(listen_host, "0.0.0.0")
        self.assertEqual(demo["environment"]["UAVTRACK_SERVER_METRICS"], f"server:{port}")
        self.assertIn(f"127.0.0.1:{port}:{port}/tcp", server["ports"])


if __name__ == "__main__":
    unittest.main()
