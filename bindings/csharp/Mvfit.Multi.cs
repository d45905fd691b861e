// Mvfit.Multi.cs - several people: association across views, tracking with
// stable ids, one body per person (mvfit/multi.h). A frame is every view's
// people, view after view, each [K][x, y, confidence] (pixels) flattened, with
// the number of people per view.
using System;
using System.Runtime.InteropServices;

namespace Mvfit
{
    internal sealed class TrackerHandle : MvfitHandle
    {
        public TrackerHandle() { }
        protected override bool ReleaseHandle() { Native.mvfit_tracker_free(handle); return true; }
    }

    /// <summary>C struct mvfit_tracker_options (version 1, 112 bytes).</summary>
    [StructLayout(LayoutKind.Sequential)]
    internal struct NativeTrackerOptions
    {
        public uint version;
        public int fit;
        public double fps;
        public uint num_keypoints, max_people, min_hits, min_hits_two_views, max_missed, min_keypoints, min_views,
                    shape_frames;
        public int take, reserved_;
        public double epipolar_px, join_px, min_confidence, gate_m, tentative_gate_m, max_speed_mps;
        public IntPtr triangulation;
    }

    [StructLayout(LayoutKind.Sequential)]
    internal struct NativeTrackerFrameSummary
    {
        public uint version, reserved_;
        public UIntPtr frame, detections, detections_assigned, people, tracks_observed, tracks_confirmed,
                       tracks_ended, fits, fits_failed;
        public double association_seconds, tracking_seconds, fit_seconds;
    }

    [StructLayout(LayoutKind.Sequential)]
    internal struct NativeTrackInfo
    {
        public uint version;
        public int id, live, reserved_;
        public UIntPtr first_frame, last_seen, frames_observed, frames_fitted;
    }

    [StructLayout(LayoutKind.Sequential)]
    internal struct NativeTakeSummary
    {
        public uint version;
        public int iterations, factorizations, converged, reserved_;
        public double objective_before, objective_after, seconds, factor_seconds, eval_seconds;
    }

    /// <summary>Creation-time options; a new instance holds the library's defaults (multi.h documents each).</summary>
    public sealed class TrackerOptions
    {
        public bool Fit;
        public double Fps;
        public int NumKeypoints;  // 0: the fitter's layout (required without a fitter)
        public int MaxPeople, MinHits, MinHitsTwoViews, MaxMissed, MinKeypoints, MinViews, ShapeFrames;
        public bool Take;
        public double EpipolarPx, JoinPx, MinConfidence, GateM, TentativeGateM, MaxSpeedMps;
        public TriangulateOptions Triangulation;  // null: the fitter's settings (or the defaults)

        public TrackerOptions()
        {
            var o = new NativeTrackerOptions();
            Native.Check(Native.mvfit_tracker_options_init(ref o, 1));
            Fit = o.fit != 0; Fps = o.fps; NumKeypoints = (int)o.num_keypoints; MaxPeople = (int)o.max_people;
            MinHits = (int)o.min_hits; MinHitsTwoViews = (int)o.min_hits_two_views; MaxMissed = (int)o.max_missed;
            MinKeypoints = (int)o.min_keypoints; MinViews = (int)o.min_views; ShapeFrames = (int)o.shape_frames;
            Take = o.take != 0; EpipolarPx = o.epipolar_px; JoinPx = o.join_px; MinConfidence = o.min_confidence;
            GateM = o.gate_m; TentativeGateM = o.tentative_gate_m; MaxSpeedMps = o.max_speed_mps;
        }

        static uint Count(int v, string name)
        {
            if (v < 0) throw new MvfitException(ErrorCode.InvalidArgument, name + " must be >= 0");
            return (uint)v;
        }

        internal NativeTrackerOptions ToNative(IntPtr triangulation)
        {
            return new NativeTrackerOptions
            {
                version = 1, fit = Fit ? 1 : 0, fps = Fps, num_keypoints = Count(NumKeypoints, "NumKeypoints"),
                max_people = Count(MaxPeople, "MaxPeople"), min_hits = Count(MinHits, "MinHits"),
                min_hits_two_views = Count(MinHitsTwoViews, "MinHitsTwoViews"), max_missed = Count(MaxMissed, "MaxMissed"),
                min_keypoints = Count(MinKeypoints, "MinKeypoints"), min_views = Count(MinViews, "MinViews"),
                shape_frames = Count(ShapeFrames, "ShapeFrames"), take = Take ? 1 : 0, epipolar_px = EpipolarPx,
                join_px = JoinPx, min_confidence = MinConfidence, gate_m = GateM, tentative_gate_m = TentativeGateM,
                max_speed_mps = MaxSpeedMps, triangulation = triangulation,
            };
        }
    }

    /// <summary>What one frame did.</summary>
    public sealed class FrameSummary
    {
        public long Frame, Detections, DetectionsAssigned, People, TracksObserved, TracksConfirmed, TracksEnded,
                    Fits, FitsFailed;
        public double AssociationSeconds, TrackingSeconds, FitSeconds;
    }

    public sealed class TrackInfo
    {
        public int Id;
        public bool Live;  // may be observed again
        public long FirstFrame, LastSeen, FramesObserved, FramesFitted;
    }

    public sealed class RefineSummary
    {
        public int Iterations, Factorizations;
        public bool Converged;
        public double ObjectiveBefore, ObjectiveAfter, Seconds;
    }

    /// <summary>Associates, tracks and fits people frame after frame. One thread at a time.</summary>
    public sealed class Tracker : IDisposable
    {
        readonly TrackerHandle handle;
        readonly int views, numKeypoints;

        /// <summary>fitter: the template of every track's fitter (copied now), or null with Fit false and NumKeypoints set.</summary>
        public Tracker(Rig rig, Fitter fitter, TrackerOptions options = null)
        {
            if (rig == null) throw new ArgumentNullException("rig");
            options = options ?? new TrackerOptions();
            IntPtr tri = IntPtr.Zero;
            try
            {
                if (options.Triangulation != null)
                {
                    tri = Marshal.AllocHGlobal(Marshal.SizeOf(typeof(NativeTriangulateOptions)));
                    Marshal.StructureToPtr(options.Triangulation.ToNative(), tri, false);
                }
                var o = options.ToNative(tri);
                int rc = fitter == null ? Native.mvfit_tracker_new(out handle, rig.Handle, IntPtr.Zero, ref o)
                                        : Native.mvfit_tracker_new(out handle, rig.Handle, fitter.Handle, ref o);
                Native.Check(rc);
            }
            finally
            {
                if (tri != IntPtr.Zero) Marshal.FreeHGlobal(tri);
            }
            views = rig.NumCameras;
            numKeypoints = options.NumKeypoints > 0 || fitter == null ? options.NumKeypoints : fitter.NumKeypoints;
        }

        public void Dispose() { handle.Dispose(); }

        public int NumKeypoints { get { return numKeypoints; } }

        /// <summary>Adds the next frame: keypoints holds every view's people, view after view; numPeople[v] in view v.</summary>
        public FrameSummary AddFrame(double[] keypoints, int[] numPeople)
        {
            if (numPeople == null) throw new ArgumentNullException("numPeople");
            long people = 0;
            var counts = new UIntPtr[numPeople.Length];
            for (int v = 0; v < numPeople.Length; v++)
            {
                if (numPeople[v] < 0) throw new MvfitException(ErrorCode.InvalidArgument, "numPeople[" + v + "] < 0");
                counts[v] = new UIntPtr((uint)numPeople[v]);
                people += numPeople[v];
            }
            int have = keypoints == null ? 0 : keypoints.Length;
            if (have != people * numKeypoints * 3)
                throw new MvfitException(ErrorCode.Shape, have + " values for " + people + " people of " + numKeypoints +
                                         " keypoints x [x, y, confidence]");
            var s = new NativeTrackerFrameSummary { version = 1 };
            Native.Check(Native.mvfit_tracker_add_frame(ref s, handle, have == 0 ? null : keypoints, counts,
                                                        new UIntPtr((uint)counts.Length), new UIntPtr((uint)numKeypoints)));
            return new FrameSummary
            {
                Frame = (long)s.frame.ToUInt64(), Detections = (long)s.detections.ToUInt64(),
                DetectionsAssigned = (long)s.detections_assigned.ToUInt64(), People = (long)s.people.ToUInt64(),
                TracksObserved = (long)s.tracks_observed.ToUInt64(), TracksConfirmed = (long)s.tracks_confirmed.ToUInt64(),
                TracksEnded = (long)s.tracks_ended.ToUInt64(), Fits = (long)s.fits.ToUInt64(),
                FitsFailed = (long)s.fits_failed.ToUInt64(), AssociationSeconds = s.association_seconds,
                TrackingSeconds = s.tracking_seconds, FitSeconds = s.fit_seconds,
            };
        }

        public long NumFrames
        {
            get
            {
                UIntPtr n;
                Native.Check(Native.mvfit_tracker_num_frames(out n, handle));
                return (long)n.ToUInt64();
            }
        }

        delegate int IdsCall(int[] o, UIntPtr cap, out UIntPtr n, TrackerHandle t);

        int[] Ids(IdsCall f)
        {
            UIntPtr n;
            Native.Check(f(null, UIntPtr.Zero, out n, handle));
            var o = new int[(int)n.ToUInt64()];
            Native.Check(f(o, n, out n, handle));
            return o;
        }

        /// <summary>Ids of the confirmed tracks observed in the last frame, ascending.</summary>
        public int[] Observed() { return Ids(Native.mvfit_tracker_observed); }

        /// <summary>Ids of every confirmed track held (live or ended), ascending.</summary>
        public int[] TrackIds() { return Ids(Native.mvfit_tracker_ids); }

        /// <summary>Per detection of the last frame (in the order given), its track's id or -1.</summary>
        public int[] Assignment() { return Ids(Native.mvfit_tracker_assignment); }

        public TrackInfo Track(int id)
        {
            var i = new NativeTrackInfo { version = 1 };
            Native.Check(Native.mvfit_tracker_track(ref i, handle, id));
            return new TrackInfo
            {
                Id = i.id, Live = i.live != 0, FirstFrame = (long)i.first_frame.ToUInt64(),
                LastSeen = (long)i.last_seen.ToUInt64(), FramesObserved = (long)i.frames_observed.ToUInt64(),
                FramesFitted = (long)i.frames_fitted.ToUInt64(),
            };
        }

        /// <summary>Track id's triangulated keypoints in a frame (NaN where missing).</summary>
        public Triangulation Points(int id, long frame)
        {
            var t = new Triangulation(numKeypoints);
            UIntPtr n;
            Native.Check(Native.mvfit_tracker_track_points(t.Points, t.Info, new UIntPtr((uint)numKeypoints), out n,
                                                           handle, id, new UIntPtr((ulong)frame)));
            return t;
        }

        /// <summary>Per view, the index within that view of the detection track id was made of (-1: none).</summary>
        public int[] Detections(int id, long frame)
        {
            var d = new int[views];
            UIntPtr n;
            Native.Check(Native.mvfit_tracker_track_detections(d, new UIntPtr((uint)views), out n, handle, id,
                                                               new UIntPtr((ulong)frame)));
            return d;
        }

        /// <summary>Track id's body in a frame: refined if Refine covered it, else the per-frame fit.</summary>
        public FitResult Result(int id, long frame)
        {
            FitResultHandle h;
            int rc = Native.mvfit_tracker_track_result(out h, handle, id, new UIntPtr((ulong)frame));
            if (rc != 0)
            {
                h.Dispose();
                throw Native.LastError(rc);
            }
            return new FitResult(h);
        }

        /// <summary>Refines track id's take over frames [first, first + count) (clipped to what it holds).</summary>
        public RefineSummary Refine(int id, long first, long count)
        {
            var s = new NativeTakeSummary { version = 1 };
            Native.Check(Native.mvfit_tracker_refine(ref s, handle, id, new UIntPtr((ulong)first), new UIntPtr((ulong)count)));
            return new RefineSummary
            {
                Iterations = s.iterations, Factorizations = s.factorizations, Converged = s.converged != 0,
                ObjectiveBefore = s.objective_before, ObjectiveAfter = s.objective_after, Seconds = s.seconds,
            };
        }

        public void SetTakeParam(TakeParam p, double value) { Native.Check(Native.mvfit_tracker_set_take_param(handle, (int)p, value)); }

        public double GetTakeParam(TakeParam p)
        {
            double v;
            Native.Check(Native.mvfit_tracker_get_take_param(out v, handle, (int)p));
            return v;
        }

        /// <summary>Frees what the frames before `before` hold and the tracks that ended before it.</summary>
        public void Release(long before) { Native.Check(Native.mvfit_tracker_release(handle, new UIntPtr((ulong)before))); }
    }

    internal static partial class Native
    {
        [DllImport(Lib)] internal static extern int mvfit_tracker_options_init(ref NativeTrackerOptions o, uint version);
        [DllImport(Lib)] internal static extern int mvfit_tracker_new(out TrackerHandle t, RigHandle rig, FitterHandle fitter,
            ref NativeTrackerOptions o);
        [DllImport(Lib)] internal static extern int mvfit_tracker_new(out TrackerHandle t, RigHandle rig, IntPtr noFitter,
            ref NativeTrackerOptions o);
        [DllImport(Lib)] internal static extern void mvfit_tracker_free(IntPtr t);
        [DllImport(Lib)] internal static extern int mvfit_tracker_add_frame(ref NativeTrackerFrameSummary s, TrackerHandle t,
            double[] keypoints, UIntPtr[] numPeople, UIntPtr numViews, UIntPtr numKeypoints);
        [DllImport(Lib)] internal static extern int mvfit_tracker_num_frames(out UIntPtr n, TrackerHandle t);
        [DllImport(Lib)] internal static extern int mvfit_tracker_observed([Out] int[] o, UIntPtr cap, out UIntPtr n, TrackerHandle t);
        [DllImport(Lib)] internal static extern int mvfit_tracker_ids([Out] int[] o, UIntPtr cap, out UIntPtr n, TrackerHandle t);
        [DllImport(Lib)] internal static extern int mvfit_tracker_assignment([Out] int[] o, UIntPtr cap, out UIntPtr n, TrackerHandle t);
        [DllImport(Lib)] internal static extern int mvfit_tracker_track(ref NativeTrackInfo i, TrackerHandle t, int id);
        [DllImport(Lib)] internal static extern int mvfit_tracker_track_points([Out] double[] points, [Out] TriangulatedInfo[] info,
            UIntPtr cap, out UIntPtr n, TrackerHandle t, int id, UIntPtr frame);
        [DllImport(Lib)] internal static extern int mvfit_tracker_track_detections([Out] int[] o, UIntPtr cap, out UIntPtr n,
            TrackerHandle t, int id, UIntPtr frame);
        [DllImport(Lib)] internal static extern int mvfit_tracker_track_result(out FitResultHandle r, TrackerHandle t, int id,
            UIntPtr frame);
        [DllImport(Lib)] internal static extern int mvfit_tracker_refine(ref NativeTakeSummary s, TrackerHandle t, int id,
            UIntPtr first, UIntPtr count);
        [DllImport(Lib)] internal static extern int mvfit_tracker_set_take_param(TrackerHandle t, int p, double v);
        [DllImport(Lib)] internal static extern int mvfit_tracker_get_take_param(out double v, TrackerHandle t, int p);
        [DllImport(Lib)] internal static extern int mvfit_tracker_release(TrackerHandle t, UIntPtr before);
    }
}
