# The detector and tracker configs of the sessions, in protobuf text format
# (proto/uavtrack/v1/detector_config.proto, tracker_config.proto; every
# default is explained there). The server reads no config file: a session's
# configs come with its CreateSession. The programs that create sessions
# (uavtrack_replay, the Mid-360 bridge) read these files, mounted at
# /etc/uavtrack, with --detector_config /etc/uavtrack/detector.textproto
# --tracker_config /etc/uavtrack/tracker.textproto. tests/deploy checks that
# both parse and validate.
apiVersion: v1
kind: ConfigMap
metadata:
  name: uavtrack-configs
  labels:
    app.kubernetes.io/name: uavtrack-server
data:
  detector.textproto: |
    # The paper's S1 preset (Table I: eps0 0.8 m, minPts 1, voxel 0.06 m,
    # all three validation layers), with the ROI of the site written out
    # so that it can be changed here.
    preset: "S1"
    roi {
      h_min: -10.0
      r_max: 30.0
    }
  tracker.textproto: |
    # IMM with JPDA association (the defaults): the paper's finding is that
    # JPDA keeps identities through crossings at almost no cost in MOTA.
    association: ASSOCIATION_JPDA
    management {
      confirm_hits: 3
      confirm_window: 5
      delete_after: 10.0
    }
