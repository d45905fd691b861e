// Several people: two bodies of the embedded model walking past each other
// before four cameras, with a false detection per view, tracked and fitted.
using System;
using System.Runtime.InteropServices;

namespace Mvfit.Tests
{
    public static class MultiTests
    {
        const int K = 25, Frames = 14;

        public static void StructLayoutsMatchC()
        {
            var asm = typeof(Tracker).Assembly;
            Check.Equal(112, Marshal.SizeOf(asm.GetType("Mvfit.NativeTrackerOptions")), "mvfit_tracker_options");
            Check.Equal(56, (int)Marshal.OffsetOf(asm.GetType("Mvfit.NativeTrackerOptions"), "epipolar_px"), "epipolar_px offset");
            Check.Equal(104, Marshal.SizeOf(asm.GetType("Mvfit.NativeTrackerFrameSummary")), "mvfit_tracker_frame_summary");
            Check.Equal(48, Marshal.SizeOf(asm.GetType("Mvfit.NativeTrackInfo")), "mvfit_track_info");
            Check.Equal(64, Marshal.SizeOf(asm.GetType("Mvfit.NativeTakeSummary")), "mvfit_take_summary");
        }

        static BodyParams Truth(int p, int f)
        {
            double s = Math.Sin(0.3 * f + p);
            var b = new BodyParams { Betas = new[] { p == 0 ? 0.8 : -0.8, 0.2 } };
            b.Pose[1] = p == 0 ? 1.57 : -1.57;
            b.Pose[3] = -0.4 * s;
            b.Pose[6] = 0.4 * s;
            b.Pose[3 * 16 + 2] = -1.1;
            b.Pose[3 * 17 + 2] = 1.1;
            b.Trans = new[] { p == 0 ? -0.8 + 0.05 * f : 0.8 - 0.05 * f, 0.0, p == 0 ? 0.25 : -0.25 };
            return b;
        }

        public static void TwoPeopleTrackedAndFitted()
        {
            Model m = ModelTests.Shared;
            using (var layout = Layout.Builtin("BODY_25"))
            using (Rig rig = Rig.FromCameras(CameraTests.RingCameras()))
            using (var fitter = new Fitter(m))
            {
                fitter.SetLayout(layout);
                var o = new TrackerOptions { Fps = 30 };
                Check.True(o.Fit && o.Take && o.MinHits == 3 && o.JoinPx == 50, "defaults");
                using (var t = new Tracker(rig, fitter, o))
                {
                    Check.Equal(K, t.NumKeypoints, "keypoints");
                    int V = rig.NumCameras;
                    var idOf = new[] { -1, -1 };
                    var truth = new double[Frames][][];
                    for (int f = 0; f < Frames; f++)
                    {
                        truth[f] = new[] { layout.KeypointsOn(m, Truth(0, f)), layout.KeypointsOn(m, Truth(1, f)) };
                        var rows = new double[V * 3 * K * 3];
                        var who = new int[V * 3];
                        var counts = new int[V];
                        int r = 0;
                        for (int v = 0; v < V; v++)
                        {
                            counts[v] = 3;
                            for (int i = 0; i < 3; i++, r++)
                            {
                                who[r] = i < 2 ? (f + v + i) % 2 : -1;
                                double[] px = i < 2 ? rig.Project(v, truth[f][who[r]]) : null;
                                for (int k = 0; k < K; k++)
                                {
                                    int at = (r * K + k) * 3;
                                    rows[at] = px != null ? px[2 * k] : 100 + 37 * k;
                                    rows[at + 1] = px != null ? px[2 * k + 1] : 80 + 13 * ((k * 7) % 11);
                                    rows[at + 2] = px != null ? 0.9 : 0.5;
                                }
                            }
                        }
                        FrameSummary s = t.AddFrame(rows, counts);
                        Check.Equal((long)f, s.Frame, "frame number");
                        Check.Equal(2L, s.People, "people");
                        int[] a = t.Assignment();
                        for (int i = 0; i < a.Length; i++)
                        {
                            if (f < 2 || who[i] < 0) { Check.Equal(-1, a[i], "no id before confirmation / for a false detection"); continue; }
                            if (idOf[who[i]] < 0) idOf[who[i]] = a[i];
                            Check.Equal(idOf[who[i]], a[i], "a person's detections keep its id");
                        }
                    }
                    Check.Equal(2, t.TrackIds().Length, "two ids");
                    Check.Equal(2, t.Observed().Length, "both observed");
                    for (int p = 0; p < 2; p++)
                    {
                        int id = idOf[p];
                        TrackInfo info = t.Track(id);
                        Check.True(info.Live && info.FirstFrame == 0 && info.FramesObserved == Frames, "track info");
                        Triangulation tri = t.Points(id, 6);
                        Check.Equal(TriStatus.Ok, tri.Info[0].Status, "triangulated");
                        int[] det = t.Detections(id, 5);
                        for (int v = 0; v < V; v++) Check.Equal((5 + v) % 2 == p ? 0 : 1, det[v], "detection index in view " + v);
                        RefineSummary rs = t.Refine(id, 0, Frames);
                        Check.True(rs.ObjectiveAfter < rs.ObjectiveBefore, "refinement lowers the objective");
                        double err = 0;
                        for (int f = 0; f < Frames; f++)
                            using (FitResult res = t.Result(id, f))
                            {
                                double[] kp = res.Keypoints();
                                for (int k = 0; k < K; k++) err += ModelTests.Dist(kp, k, truth[f][p], k) / (K * Frames);
                            }
                        Console.WriteLine("     person " + p + " (id " + id + "): " + (err * 1e3).ToString("F1") + " mm refined");
                        Check.True(err < 0.003, "noise-free detections: " + err + " m");  // measured 1.2 mm (Rust test)
                    }
                    Check.Throws(ErrorCode.NotFound, () => t.Track(7), "unknown id");
                    Check.Throws(ErrorCode.NoData, () => t.Points(0, 99), "frame not held");
                    Check.Throws(ErrorCode.Shape, () => t.AddFrame(new double[3], new[] { 1, 0, 0, 0 }), "rows vs counts");
                    Check.Throws(ErrorCode.InvalidArgument, () => t.AddFrame(null, new[] { 0, 0 }), "wrong view count");
                    Check.Throws(ErrorCode.InvalidArgument, () => t.SetTakeParam(TakeParam.PoseAcceleration, -1), "bound");
                    t.SetTakeParam(TakeParam.PoseAcceleration, 0.02);
                    Check.Near(0.02, t.GetTakeParam(TakeParam.PoseAcceleration), 0, "take param");
                    FrameSummary e = t.AddFrame(null, new[] { 0, 0, 0, 0 });
                    Check.Equal(0L, e.People, "an empty frame");
                    t.Release(5);
                }
                Check.Throws(ErrorCode.InvalidArgument, () => new Tracker(rig, null), "fitting needs a fitter");
                using (var bare = new Tracker(rig, null, new TrackerOptions { Fit = false, NumKeypoints = K }))
                    Check.Equal(0L, bare.AddFrame(null, new[] { 0, 0, 0, 0 }).People, "tracking only");
            }
        }
    }
}
