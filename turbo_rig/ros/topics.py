"""Topic names, message types, QoS and the labelled waveform layout shared by the rig nodes.

One quantity per topic, SI units (m, rad/s, Pa, s), standard messages. Probe topics are
``/rig/<bearing>/<journal|ring>/...``; bearing names come from the config (e.g.
``compressor``, ``turbine``). The table :data:`TOPICS` is also what the README documents.
"""
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy,
                       qos_profile_sensor_data)

NS = '/rig'

# setpoints and progress (sweep -> simulator)
SPEED_SETPOINT = NS + '/setpoint/speed'               # sensor_msgs/JointState, rad/s
FEED_SETPOINT = NS + '/setpoint/feed_pressure'        # sensor_msgs/FluidPressure, Pa
SWEEP_PROGRESS = NS + '/sweep/progress'               # std_msgs/Float64, fraction 0..1
SWEEP_DONE = NS + '/sweep/done'                       # std_msgs/Bool (latched)
# simulator outputs
SPEEDS = NS + '/speeds'                               # sensor_msgs/JointState, rad/s
WAVEFORM = NS + '/waveform'                           # std_msgs/Float64MultiArray
# the chunk's keyphasor samples of every probe: revolutions x (t, x, y per probe)
KEYPHASORS = NS + '/keyphasors'                       # std_msgs/Float64MultiArray, s, m
ECCENTRICITY = NS + '/film/eccentricity'              # std_msgs/Float64MultiArray, e/C
FILM_TEMPERATURE = NS + '/film/temperature'          # std_msgs/Float64MultiArray, K
FEED_PRESSURE = NS + '/feed_pressure'                 # sensor_msgs/FluidPressure, Pa
SIM_RTF = NS + '/sim/real_time_factor'                # std_msgs/Float64
CLOCK = '/clock'
DIAGNOSTICS = '/diagnostics'
# analyzer outputs
AN = NS + '/analysis'
EVENTS = AN + '/events'                               # diagnostic_msgs/DiagnosticArray
# sim time (s) of the last waveform sample the analyzer has taken in: back-pressure for the
# simulator, which holds its next chunk while the analyzer is too many blocks behind
ANALYZER_PROGRESS = AN + '/progress'                  # std_msgs/Float64, s


def probe_topic(bearing, part, what):
    """``/rig/<bearing>/<journal|ring>/<position|orbit|keyphasor>``."""
    return '%s/%s/%s/%s' % (NS, bearing, part, what)


def analysis_topic(bearing, part, what):
    """``/rig/analysis/<bearing>/<journal|ring>/<what>``."""
    return '%s/%s/%s/%s' % (AN, bearing, part, what)


def frame_id(bearing, part):
    """Frame of journal and ring probes: bearing housing centre, x horizontal, y vertical."""
    return '%s_housing' % bearing


# QoS (REP 2003): publish reliable; sensor streams subscribed with sensor-data QoS
# depth 500: a reliable KEEP_LAST writer overwrites samples a starved reader has not yet
# acknowledged; at depth 50 a loaded run lost 1 of 620 analysis windows on one topic
RELIABLE = QoSProfile(depth=500, reliability=ReliabilityPolicy.RELIABLE,
                      history=HistoryPolicy.KEEP_LAST, durability=DurabilityPolicy.VOLATILE)
LATCHED = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                     history=HistoryPolicy.KEEP_LAST,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
SENSOR = qos_profile_sensor_data
# the analyzer must not lose waveform blocks: reliable, deep queue
BLOCKS = QoSProfile(depth=200, reliability=ReliabilityPolicy.RELIABLE,
                    history=HistoryPolicy.KEEP_LAST, durability=DurabilityPolicy.VOLATILE)
# once-per-revolution streams (keyphasor, orbit): 500 messages per simulated second per
# probe at 30,000 rpm, so a recorder lagging by a second of sim time (seconds of wall time
# on a loaded machine) would overrun depth 500; 4,000 = 8 s of sim time at 30,000 rpm, at
# most ~2.5 MB per orbit writer (600-byte polygons)
PER_REV = QoSProfile(depth=4000, reliability=ReliabilityPolicy.RELIABLE,
                     history=HistoryPolicy.KEEP_LAST, durability=DurabilityPolicy.VOLATILE)

# end of the analysis (latched): its counts, so a recorder finalises only once it has them
ANALYSIS_DONE = AN + '/done'                          # diagnostic_msgs/DiagnosticArray
# RViz: orbits, centres and clearance circles in the housing frames (turbo_rig.ros.markers)
MARKERS = NS + '/markers'                             # visualization_msgs/MarkerArray


# ------------------------------------------------------------ waveform layout
def waveform_layout(msg, n_samples, channels, sample_rate_hz):
    """Fill ``msg.layout`` (Float64MultiArray): dim 0 samples, dim 1 channels, row major.

    dim[0].label = ``samples@<fs>Hz``; dim[1].label = channel names joined by ``,``, each
    ``name[unit]``; data[i*n_channels + j] is sample i of channel j.
    """
    return table_layout(msg, 'samples@%.9gHz' % sample_rate_hz, n_samples, channels)


def table_layout(msg, rows_label, n_rows, channels):
    """Fill ``msg.layout`` (Float64MultiArray): dim 0 ``rows_label`` (n_rows), dim 1 the
    channels (names ``name[unit]`` joined by ``,``), row major.
    """
    from std_msgs.msg import MultiArrayDimension
    nc = len(channels)
    msg.layout.dim = [
        MultiArrayDimension(label=rows_label, size=n_rows, stride=n_rows * nc),
        MultiArrayDimension(label=','.join(channels), size=nc, stride=nc),
    ]
    msg.layout.data_offset = 0
    return msg


def parse_table(msg):
    """``(channel_names, data[n_rows, n_channels])`` of a :func:`table_layout` message."""
    import numpy as np
    d0, d1 = msg.layout.dim[0], msg.layout.dim[1]
    data = np.asarray(msg.data, dtype=float)[msg.layout.data_offset:]
    return d1.label.split(','), data.reshape(d0.size, d1.size)


def parse_waveform(msg):
    """Return ``(fs_hz, channel_names, data[n_samples, n_channels])`` of a waveform block."""
    fs = float(msg.layout.dim[0].label.split('@', 1)[1].rstrip('Hz'))
    return (fs,) + parse_table(msg)


def labelled_array(msg, labels, values):
    """Fill a 1-D Float64MultiArray whose dim label lists the element names."""
    from std_msgs.msg import MultiArrayDimension
    msg.layout.dim = [MultiArrayDimension(label=','.join(labels), size=len(values),
                                          stride=len(values))]
    msg.data = [float(v) for v in values]
    return msg


def spectrum_cdr(orders, amplitudes):
    """A spectrum as the CDR bytes of a 2 x n Float64MultiArray (to publish raw): row 0 the
    order (x shaft speed), row 1 the amplitude (m).
    """
    import numpy as np

    from turbo_rig.ros import cdr
    n = len(orders)
    data = np.concatenate([np.asarray(orders, dtype=float).ravel(),
                           np.asarray(amplitudes, dtype=float).ravel()])
    return cdr.float64_multi_array([('order,amplitude[m]', 2, 2 * n), ('bins', n, n)], data)


def stamp_to_s(stamp):
    """builtin_interfaces/Time -> seconds."""
    return stamp.sec + 1e-9 * stamp.nanosec


def s_to_stamp(t, stamp):
    """Write seconds ``t`` into a builtin_interfaces/Time."""
    ns = int(round(t * 1e9))
    stamp.sec = ns // 1_000_000_000
    stamp.nanosec = ns % 1_000_000_000
    return stamp
