"""rerun view of the rig: orbits, Poincare points, spectra, waterfall, speed and onset timeline.

Entity tree (lengths in micrometres for reading, time on the ``sim_time`` timeline)::

    rig/speed/{shaft,<bearing>_ring,setpoint}      rad/s
    rig/<bearing>/<journal|ring>/orbit              last revolution (LineStrips2D)
    rig/<bearing>/<journal|ring>/poincare           once-per-rev points (last N revolutions)
    rig/<bearing>/<journal|ring>/clearance          clearance circle (static): journal
                                                    C_i + C_o, ring C_o, about the housing
    rig/<bearing>/axes                              x and y axes with tick labels in um
    rig/<bearing>/<part>/spectrum                   amplitude vs order (BarChart)
    rig/<bearing>/<part>/waterfall                  image: rows = shaft speed (highest on
                                                    top), columns = order 0..max_order
    rig/<bearing>/<part>/waterfall_axes             speed and order labels of the image
    rig/<bearing>/<part>/subsync_ratio|amplitude    scalars
    rig/events                                      onset / clearance / contact (TextLog,
                                                    levels as on /rig/analysis/events)

Orbits are drawn in the housing frame with y up (rerun's 2D y runs down, so y is negated),
inside fixed bounds of 1.15 x the journal clearance circle. Every series has its own
colour from one palette; the time panel follows the newest data, live and in a file.

A :class:`RigView` writes an ``.rrd`` (FileSink) and optionally serves the stream live on
127.0.0.1 only (GrpcServerSink bound to loopback; rerun's serve_* helpers bind 0.0.0.0).
"""
import collections

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

UM = 1e6
# distinguishable series colours (matplotlib's tab10)
PALETTE = [(31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189),
           (140, 86, 75), (227, 119, 194), (127, 127, 127), (188, 189, 34), (23, 190, 207)]
VIEWER_PORT = 9876     # the rerun viewer's own gRPC port: serving there breaks the viewer
LEVELS = {0: 'INFO', 1: 'WARN', 2: 'ERROR'}     # DiagnosticStatus OK / WARN / ERROR


#: the waterfall image is re-logged at most every this many frames (``frame_period``)
WATERFALL_FRAMES = 5


def level_name(level):
    """rerun log level of a DiagnosticStatus level (bytes or int) or a level name."""
    if isinstance(level, bytes):
        level = level[0]
    if isinstance(level, int):
        return LEVELS.get(level, 'WARN')
    return str(level)


class BarValues:
    """A 1-D float32 array as the arrow TensorData of a ``rr.BarChart``'s values, built from
    buffers: 13-25 us against 360-520 us for rerun's own conversion (a bar chart logged
    0.30-0.37 instead of 0.72-0.83 ms).

    ``usable`` is False when the result is not exactly what ``rr.BarChart`` builds itself
    (another rerun's TensorData layout); :meth:`RigView.spectrum` then uses ``rr.BarChart``.
    """

    def __init__(self):
        import pyarrow as pa
        self._pa = pa
        self._type = rr.BarChart(np.zeros(2, np.float32)).values.as_arrow_array().type
        try:
            union = self._type.field('buffer').type
            self._idx = [f.name for f in list(union)].index('F32')
            self._union = union
            self._f32 = union[self._idx].type
            self._children = [pa.nulls(0, type=f.type) for f in list(union)]
            self._type_ids = pa.array([self._idx], type=pa.int8()).buffers()[1]
            self._offsets = pa.array([0], type=pa.int32()).buffers()[1]
            self._names = pa.array([None], type=self._type.field('names').type)
            self._shapes = {}
            probe = np.array([0.25, 1.5, 3.0], np.float32)
            self.usable = self(probe).equals(rr.BarChart(probe).values.as_arrow_array())
        except Exception:       # another layout: rerun's own conversion
            self.usable = False

    def __call__(self, values):
        pa = self._pa
        v = np.ascontiguousarray(values, dtype=np.float32).ravel()
        n = v.size
        shape = self._shapes.get(n)
        if shape is None:
            shape = self._shapes[n] = pa.array([[n]], type=self._type.field('shape').type)
        children = list(self._children)
        children[self._idx] = pa.Array.from_buffers(
            self._f32, 1, [None, pa.py_buffer(np.array([0, n], np.int32))],
            children=[pa.Array.from_buffers(self._f32.value_type, n, [None, pa.py_buffer(v)])])
        union = pa.Array.from_buffers(type=self._union, length=1,
                                      buffers=[None, self._type_ids, self._offsets],
                                      children=children)
        return pa.Array.from_buffers(type=self._type, length=1, buffers=[None],
                                     children=[shape, self._names, union])


def circle(radius, n=121):
    """(n, 2) points of a circle of ``radius`` about the origin."""
    th = np.linspace(0.0, 2 * np.pi, n)
    return np.column_stack([radius * np.cos(th), radius * np.sin(th)])


class RigView:
    """Logs rig data into one rerun recording (file and/or loopback live server)."""

    def __init__(self, probes, rrd_path=None, serve_port=0, application_id='turbo_rig',
                 poincare_keep=400, waterfall_rows=120, max_order=2.0, n_order_bins=120,
                 poincare_every=8, clearances=None, frame_period=0.04):
        self.probes = list(probes)               # [(bearing, part)]
        # sim seconds between two drawings of a probe's orbit, Poincare set or spectrum bar
        # chart (0.04: 25 frames per second at real time, what a screen shows); the time
        # series (speeds, subsynchronous ratio and amplitude) keep every sample
        self.frame_period = float(frame_period)
        self._drawn = {}
        self._series = {}
        self._bar_orders = {}           # spectrum path -> the orders of its last bar chart
        self.max_order = float(max_order)
        # bearing -> (inner, outer) film clearance (m): circles and orbit bounds
        self.clearances = dict(clearances or {})
        if int(serve_port) == VIEWER_PORT:
            from turbo_rig.config.errors import ConfigError
            raise ConfigError('rerun_port', '%d is the rerun viewer\'s own port (the viewer '
                              'would find it taken and exit)' % VIEWER_PORT,
                              'another free port, e.g. 9877')
        self.colors = {}
        for k, p in enumerate(self.probes):
            self.colors[p] = PALETTE[k % len(PALETTE)]
        # batch into few large chunks: a live rig logs small rows at a high rate, and one
        # chunk per row would make the .rrd several times larger
        batcher = rr.ChunkBatcherConfig(flush_tick=1.0 if serve_port else 5.0,
                                        flush_num_bytes=8 * 1024 * 1024,
                                        flush_num_rows=100000)
        self.rec = rr.RecordingStream(application_id, batcher_config=batcher)
        sinks = []
        if rrd_path:
            sinks.append(rr.FileSink(str(rrd_path)))
        if serve_port:
            sinks.append(rr.GrpcServerSink(bind_ip='127.0.0.1', port=int(serve_port)))
        self.uri = None
        if not sinks:
            raise ValueError('RigView needs an rrd_path or a serve_port')
        self.rec.set_sinks(*sinks, default_blueprint=self.blueprint())
        if serve_port:
            self.uri = sinks[-1].uri
        self.rrd_path = rrd_path
        self._poincare = collections.defaultdict(lambda: collections.deque(maxlen=poincare_keep))
        self._pc_every = int(poincare_every)
        self._pc_count, self._pc_t = {}, {}
        self._wf = collections.defaultdict(list)
        self._wf_rows = waterfall_rows
        self._wf_dirty = set()
        self.order_grid = np.linspace(0.0, max_order, n_order_bins)
        self._bars = BarValues()
        self._static()

    # ------------------------------------------------------------------ layout
    def blueprint(self):
        bearings = []
        for b, _ in self.probes:
            if b not in bearings:
                bearings.append(b)
        orbit_views = [rrb.Spatial2DView(
            origin='rig/%s' % b, name='%s orbits and clearance circles, x, y (um)' % b,
            contents=['/rig/%s/%s/%s' % (b, part, what) for bb, part in self.probes
                      if bb == b for what in ('orbit', 'poincare', 'clearance')] +
            ['/rig/%s/axes' % b],
            visual_bounds=rrb.VisualBounds2D(x_range=[-self._bound(b), self._bound(b)],
                                             y_range=[-self._bound(b), self._bound(b)]))
            for b in bearings]
        first = self.probes[0] if self.probes else ('bearing', 'journal')
        spectra = [rrb.BarChartView(origin='rig/%s/%s/spectrum' % p,
                                    name='%s %s spectrum: amplitude (um) vs order' % p)
                   for p in self.probes if p[1] == 'journal']
        waterfalls = [rrb.Spatial2DView(origin='rig/%s/%s' % p,
                                        contents=['/rig/%s/%s/waterfall' % p,
                                                  '/rig/%s/%s/waterfall_axes' % p],
                                        name='%s %s waterfall: order 0..%g (across) vs shaft '
                                        'speed (rad/s, up)' % (p + (self.max_order,)))
                      for p in self.probes if p[1] == 'journal']
        timeline = rrb.Vertical(
            rrb.TimeSeriesView(origin='rig/speed', name='speed (rad/s) vs sim time (s)'),
            rrb.TimeSeriesView(origin='rig', name='sub-synchronous ratio (1) vs sim time (s)',
                               contents=['/rig/%s/%s/subsync_ratio' % p
                                         for p in self.probes]),
            rrb.TextLogView(origin='rig/events', name='events'),
        )
        return rrb.Blueprint(
            rrb.Horizontal(
                rrb.Vertical(*orbit_views) if orbit_views else rrb.Spatial2DView(origin='rig'),
                rrb.Vertical(*(spectra or [rrb.BarChartView(
                    origin='rig/%s/%s/spectrum' % first)]), *waterfalls),
                timeline,
                column_shares=[2, 2, 2]),
            rrb.BlueprintPanel(state='collapsed'), rrb.SelectionPanel(state='collapsed'),
            # follow the newest data, live and when a finished .rrd is opened
            rrb.TimePanel(state='collapsed', timeline='sim_time', play_state='following'))

    def _bound(self, bearing):
        """Half-width of the orbit panel (um): 1.15 x the journal clearance circle."""
        ci, co = self.clearances.get(bearing, (np.nan, np.nan))
        c = (ci if np.isfinite(ci) else 0.0) + (co if np.isfinite(co) else 0.0)
        return 1.15 * c * UM if c > 0 else 50.0

    def _static(self):
        r = self.rec
        r.log('rig/speed/shaft', rr.SeriesLines(names='shaft (rad/s)', widths=2.5,
                                                colors=[PALETTE[0]]), static=True)
        r.log('rig/speed/setpoint', rr.SeriesLines(names='setpoint (rad/s)', widths=1,
                                                   colors=[PALETTE[7]]), static=True)
        rings = [b for b, p in self.probes if p == 'ring']
        for k, b in enumerate(rings):      # nearly equal ring speeds: colour and width differ
            r.log('rig/speed/%s_ring' % b, rr.SeriesLines(
                names='%s ring (rad/s)' % b, colors=[PALETTE[(3 + 2 * k) % len(PALETTE)]],
                widths=3.0 - 1.5 * (k % 2)), static=True)
        for b, p in self.probes:
            r.log('rig/%s/%s/subsync_ratio' % (b, p), rr.SeriesPoints(
                names='%s %s' % (b, p), colors=[self.colors[(b, p)]], marker_sizes=3.0),
                static=True)
        for b, p in self.probes:
            # the drawings' styles, static: each frame then logs its points alone (a
            # colour and a radius logged with every frame cost 0.1 ms of its 0.2-0.3 ms)
            r.log('rig/%s/%s/orbit' % (b, p), rr.LineStrips2D.from_fields(
                colors=[self.colors[(b, p)]], radii=[0.15]), static=True)
            r.log('rig/%s/%s/poincare' % (b, p), rr.Points2D.from_fields(
                colors=[tuple(int(0.6 * c) for c in self.colors[(b, p)])],   # darker
                radii=[0.4]), static=True)
        for b in {b for b, _ in self.probes}:
            self._clearance_and_axes(b)

    def _clearance_and_axes(self, bearing):
        """Clearance circles (journal: C_i + C_o, ring: C_o about the housing centre) and
        x / y axes with tick labels (um), static.
        """
        r = self.rec
        ci, co = self.clearances.get(bearing, (np.nan, np.nan))
        radius = {'journal': (ci if np.isfinite(ci) else 0.0) + (co if np.isfinite(co)
                                                                 else 0.0),
                  'ring': co if np.isfinite(co) else 0.0}
        for b, part in self.probes:
            if b == bearing and radius[part] > 0:
                r.log('rig/%s/%s/clearance' % (b, part), rr.LineStrips2D(
                    [circle(radius[part] * UM)], colors=[self.colors[(b, part)]],
                    radii=[0.08]), static=True)
        half = self._bound(bearing)
        tick = float('%.1g' % (0.8 * half))
        grey = (150, 150, 150)
        r.log('rig/%s/axes' % bearing, rr.LineStrips2D(
            [[[-half, 0.0], [half, 0.0]], [[0.0, -half], [0.0, half]]], colors=[grey],
            radii=[0.05]), static=True)
        r.log('rig/%s/axes/ticks' % bearing, rr.Points2D(
            [[tick, 0.0], [-tick, 0.0], [0.0, -tick], [0.0, tick]], colors=[grey], radii=[0.3],
            labels=['x %+g um' % tick, 'x %+g um' % -tick, 'y %+g um' % tick,
                    'y %+g um' % -tick], show_labels=True), static=True)

    # ------------------------------------------------------------------ logging
    def _t(self, t):
        self.rec.set_time('sim_time', duration=float(t))

    def speed(self, t, name, value):
        """A speed sample (rad/s) on ``rig/speed/<name>`` (sent with :meth:`flush`)."""
        self.scalar(t, 'rig/speed/%s' % name, value)

    def scalar(self, t, path, value):
        """A time-series sample; kept until :meth:`flush` sends each series' samples in one
        column (a log call per sample costs ~0.1 ms, at 30,000 rpm 1,000 samples per
        simulated second).
        """
        times, values = self._series.setdefault(path, ([], []))
        times.append(float(t))
        values.append(float(value))

    def flush(self, force=False):
        """Send the kept time-series samples, one column per series, once they span
        ``WATERFALL_FRAMES`` frames (a column send costs ~0.3 ms, five single logs) or when
        ``force``d (at close). The analyzer calls this after every block.
        """
        t_max = max((ts[-1] for ts, _ in self._series.values() if ts), default=None)
        if t_max is None or not (self.due('series', None, t_max, WATERFALL_FRAMES) or force):
            return
        for path, (times, values) in self._series.items():
            if times:
                self.rec.send_columns(
                    path, indexes=[rr.TimeColumn('sim_time', duration=np.asarray(times))],
                    columns=rr.Scalars.columns(scalars=np.asarray(values)))
        self._series = {}

    def due(self, what, key, t, frames=1):
        """True (and the time noted) when ``what`` of probe ``key`` was last drawn at least
        ``frames`` x ``frame_period`` s of sim time before ``t`` (or never): the view's
        frame rate.
        """
        last = self._drawn.get((what, key))
        if last is not None and t < last + frames * self.frame_period - 1e-12:
            return False
        self._drawn[(what, key)] = t
        return True

    def orbits(self, bearing, part, times, strips):
        """The revolutions of one waveform block drawn together at the time of the last,
        ``times[-1]`` (s): ``strips[i]`` ((n, 2) m) is one revolution. One log call per
        block (at 30,000 rpm ten revolutions, which at one call each cost ten times more);
        a P1 orbit draws as one loop, a P2 or quasi-periodic one shows its spread.
        """
        if not len(strips) or not self.due('orbit', (bearing, part), times[-1]):
            return
        self._t(times[-1])
        # consecutive revolutions share their end points: one polyline draws them all (one
        # strip converts several times faster than ten)
        xy = np.concatenate([strips[0]] + [s[1:] for s in strips[1:]])
        pts = np.column_stack([xy[:, 0] * UM, -xy[:, 1] * UM])      # y up
        self.rec.log('rig/%s/%s/orbit' % (bearing, part), rr.LineStrips2D([pts]))

    def poincare(self, t, bearing, part, x, y):
        """Once-per-revolution sample (m); the last ``poincare_keep`` points are shown.

        The accumulated set is re-logged every ``poincare_every`` revolutions, at most once
        per ``frame_period`` (and on close), which keeps the recording linear in the run
        length.
        """
        key = (bearing, part)
        buf = self._poincare[key]
        buf.append((x * UM, -y * UM))      # y up, as the orbit
        self._pc_count[key] = self._pc_count.get(key, 0) + 1
        self._pc_t[key] = t
        if self._pc_count[key] % self._pc_every == 0 and self.due('poincare', key, t):
            self._log_poincare(key)

    def _log_poincare(self, key):
        if not self._poincare[key]:
            return
        self._t(self._pc_t[key])
        self.rec.log('rig/%s/%s/poincare' % key, rr.Points2D(np.array(self._poincare[key])))

    def spectrum(self, t, bearing, part, orders, amplitudes, speed=float('nan'), bar=True):
        """Amplitude (m) vs order -> bar chart (um; ``bar=False`` leaves it out: about 1 ms
        per chart); with the window's shaft ``speed`` (rad/s), one more waterfall row at
        that speed.
        """
        self._t(t)
        orders = np.asarray(orders, dtype=float)
        amps = np.asarray(amplitudes, dtype=float) * UM
        if bar:
            path = 'rig/%s/%s/spectrum' % (bearing, part)
            if np.array_equal(self._bar_orders.get(path), orders):
                # the same bins as the last chart (a window of a fixed number of
                # revolutions has fixed orders): the amplitudes alone, half the cost
                values = amps.astype(np.float32)
                self.rec.log(path, rr.BarChart(self._bars(values) if self._bars.usable
                                               else values))
            else:
                self._bar_orders[path] = orders
                # the bins are uniform in order: their spacing without a median over all
                width = float(orders[-1] - orders[0]) / (len(orders) - 1) \
                    if len(orders) > 1 else 0.01
                self.rec.log(path, rr.BarChart(amps.astype(np.float32),
                                               abscissa=orders.astype(np.float32),
                                               widths=np.full(len(orders), width * 0.9,
                                                              dtype=np.float32)))
        if not np.isfinite(speed):
            return
        row = np.interp(self.order_grid, orders, amps, left=0.0, right=0.0)
        key = (bearing, part)
        rows = self._wf[key]
        rows.append((float(speed), row))
        del rows[:-20000]                  # a long run by hand: the latest windows
        # the growing image is re-logged every few rows (keeps the .rrd linear in length),
        # at most every WATERFALL_FRAMES frames (an image costs ~1 ms)
        if len(rows) % max(4, len(rows) // 10) == 0 and \
                self.due('waterfall', key, t, WATERFALL_FRAMES):
            self._log_waterfall(key)
        else:
            self._wf_dirty.add(key)

    def waterfall_image(self, key):
        """(image rows x order bins, speed of the bottom and top row): each window's row
        at its shaft speed, highest speed on top; a later window at the same speed wins.
        """
        rows = self._wf[key]
        speeds = np.array([s for s, _ in rows])
        lo, hi = float(speeds.min()), float(speeds.max())
        if hi - lo < 1e-9 * max(1.0, hi):
            lo, hi = lo - 0.5, hi + 0.5
        img = np.zeros((self._wf_rows, self.order_grid.size), dtype=np.float32)
        for s, row in rows:
            k = int(round((hi - s) / (hi - lo) * (self._wf_rows - 1)))
            img[k] = row
        return img, lo, hi

    def _log_waterfall(self, key):
        if self._wf[key]:   # colour = amplitude / max
            img, lo, hi = self.waterfall_image(key)
            top = float(img.max()) or 1.0
            self.rec.log('rig/%s/%s/waterfall' % key,
                         rr.DepthImage(np.rint(255 * img / top).astype(np.uint8), meter=1.0,
                                       colormap='viridis', depth_range=[0.0, 255.0]))
            self.rec.log('rig/%s/%s/waterfall_max_um' % key, rr.Scalars(top))
            h, w = img.shape
            self.rec.log('rig/%s/%s/waterfall_axes' % key, rr.Points2D(
                [[0, h + 8], [w, h + 8], [-0.6 * w, 0], [-0.6 * w, h], [0.5 * w, -12]],
                radii=[0.5], colors=[(200, 200, 200)],
                labels=['order 0', 'order %g' % self.max_order, '%.0f rad/s' % hi,
                        '%.0f rad/s' % lo, 'colour 0..%.3g um' % top], show_labels=True))
        self._wf_dirty.discard(key)

    def event(self, t, text, level='WARN'):
        """An event line; ``level`` a rerun level name or a DiagnosticStatus level (0 OK ->
        INFO, 1 WARN, 2 ERROR, as bytes or int), so it matches the topic's level.
        """
        self._t(t)
        self.rec.log('rig/events', rr.TextLog(text, level=level_name(level)))

    def close(self):
        self.flush(force=True)
        for key in self._pc_t:
            self._log_poincare(key)
        for key in list(self._wf_dirty):
            self._log_waterfall(key)
        self.rec.flush()
        self.rec.disconnect()
