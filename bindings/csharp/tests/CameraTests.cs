// Struct layouts, layouts, rigs and triangulation.
using System;
using System.IO;
using System.Runtime.InteropServices;

namespace Mvfit.Tests
{
    public static class CameraTests
    {
        internal static Camera[] RingCameras()
        {
            var cams = new Camera[4];
            for (int i = 0; i < 4; i++)
            {
                double a = i * Math.PI / 2 + 0.3;
                cams[i] = Camera.LookAt("cam0" + i, new[] { 3.5 * Math.Sin(a), 1.2, 3.5 * Math.Cos(a) },
                                        new[] { 0.0, 0.0, 0.0 }, new[] { 0.0, 1.0, 0.0 }, 900, 1280, 720);
            }
            return cams;
        }

        internal static double[] Observe(Rig rig, double[] points, double confidence)
        {
            int n = points.Length / 3, v = rig.NumCameras;
            var obs = new double[v * n * 3];
            for (int c = 0; c < v; c++)
            {
                double[] px = rig.Project(c, points);
                for (int k = 0; k < n; k++)
                {
                    obs[(c * n + k) * 3] = px[2 * k];
                    obs[(c * n + k) * 3 + 1] = px[2 * k + 1];
                    obs[(c * n + k) * 3 + 2] = confidence;
                }
            }
            return obs;
        }

        public static void StructLayoutsMatchC()
        {
            // Sizes and offsets from the C headers (and their static_asserts).
            Check.Equal(8 + IntPtr.Size, Marshal.SizeOf(typeof(NativeErrorView)), "mvfit_error");
            Check.Equal(280, Marshal.SizeOf(typeof(Camera).Assembly.GetType("Mvfit.NativeCameraDesc")), "mvfit_camera_desc");
            Check.Equal(32, Marshal.SizeOf(typeof(TriangulatedInfo)), "mvfit_triangulated_info");
            Check.Equal(16, (int)Marshal.OffsetOf(typeof(TriangulatedInfo), "ViewMask"), "view_mask offset");
            Check.Equal(28, (int)Marshal.OffsetOf(typeof(TriangulatedInfo), "Status"), "status offset");
            Check.Equal(88, Marshal.SizeOf(typeof(ModelInfo)), "mvfit_model_info");
            Check.Equal(32, (int)Marshal.OffsetOf(typeof(ModelInfo), "RestHeight"), "rest_height offset");
            Type opts = typeof(Camera).Assembly.GetType("Mvfit.NativeTriangulateOptions");
            Check.Equal(40, Marshal.SizeOf(opts), "mvfit_triangulate_options");
            Check.Equal(24, (int)Marshal.OffsetOf(opts, "robust_threshold_px"), "robust_threshold_px offset");
            Type cam = typeof(Camera).Assembly.GetType("Mvfit.NativeCameraDesc");
            Check.Equal(120, (int)Marshal.OffsetOf(cam, "distortion"), "distortion offset");
            Check.Equal(256, (int)Marshal.OffsetOf(cam, "translation"), "translation offset");
            Check.Equal(80, Marshal.SizeOf(typeof(StageInfo)), "mvfit_fit_stage_info");
            Check.Equal(200, Marshal.SizeOf(typeof(FitSummary)), "mvfit_fit_summary");
            Check.Equal(40, (int)Marshal.OffsetOf(typeof(FitSummary), "Stage1"), "stage[0] offset");
            Check.Equal(36, Marshal.SizeOf(typeof(Camera).Assembly.GetType("Mvfit.NativeFitterOptions")), "mvfit_fitter_options");
        }

        [StructLayout(LayoutKind.Sequential)]
        struct NativeErrorView { public int code; public int reserved; public IntPtr message; }

        public static void Layouts()
        {
            string[] names = Layout.BuiltinNames();
            Check.True(Array.IndexOf(names, "BODY_25") >= 0 && Array.IndexOf(names, "HALPE_26") >= 0, "built-ins");
            using (Layout b25 = Layout.Builtin("body_25"))
            {
                Check.Equal("BODY_25", b25.Name, "name");
                Check.Equal(25, b25.NumKeypoints, "keypoints");
                AttachTerm[] nose = b25.Attachment(0);
                Check.Equal("nose", nose[0].Landmark, "BODY_25 0 is the nose landmark");
                Check.Equal(21, b25.Attachment(4)[0].Joint, "BODY_25 4 is SMPL joint 21");
                Check.Equal(4, b25.FindKeypoint(b25.KeypointName(4)), "find");
                Check.True(b25.Edges().Length >= 40, "edges");
            }
            var e = Check.Throws(ErrorCode.NotFound, () => Layout.Builtin("BODY_99"), "unknown layout");
            Check.True(e.Message.Contains("BODY_25"), "lists valid names: " + e.Message);

            var kps = new[]
            {
                new KeypointDesc { Name = "pelvis", Attach = new[] { AttachTerm.ToJoint(0) } },
                new KeypointDesc { Name = "nose", Attach = new[] { AttachTerm.ToLandmark("nose") } },
                new KeypointDesc { Name = "mid", Weight = 0.5,
                                   Attach = new[] { AttachTerm.ToJoint(16, 0.5), AttachTerm.ToJoint(17, 0.5) } },
            };
            using (Layout l = Layout.Custom("mine", kps, new[] { 0, 2, 2, 1 }))
            {
                Check.Equal("mine", l.Name, "custom name");
                Check.Equal("mid", l.KeypointName(2), "kp name");
                Check.Near(0.5, l.Weight(2), 0, "weight");
                Check.Equal(2, l.Attachment(2).Length, "blend terms");
                Check.Equal("nose", l.Attachment(1)[0].Landmark, "landmark term");
                int[] edges = l.Edges();
                Check.Equal(4, edges.Length, "edges");
                Check.Equal(2, edges[3] == 1 ? edges[2] : -1, "edge 2->1");
            }
            Check.Throws(ErrorCode.Tree, () => Layout.Custom("cyc", kps, new[] { 0, 2, 2, 1, 1, 0 }), "cycle");

            // A knee 4 cm in front of its joint, carried by the left hip's frame (1).
            var off = new[]
            {
                new KeypointDesc { Name = "pelvis", Attach = new[] { AttachTerm.ToJoint(0) } },
                new KeypointDesc { Name = "knee_front", Attach = new[] { AttachTerm.ToJointOffset(4, new[] { 0, 0, 0.04 }, 1) } },
            };
            using (Layout l = Layout.Custom("off", off, new[] { 0, 1 }))
            using (Model m = Model.Default())
            {
                AttachTerm t = l.Attachment(1)[0];
                Check.True(t.FrameJoint == 1 && t.Offset[2] == 0.04 && t.Offset[0] == 0, "offset round trip");
                Check.Equal(-1, l.Attachment(0)[0].FrameJoint, "no offset: frame -1");
                var p = new BodyParams();
                p.Pose[3] = Math.PI / 2;  // left hip flexed 90 degrees: +z turns to -y
                double[] kp = l.KeypointsOn(m, p);
                double[] j = m.Joints(p);
                Check.Near(j[13] - 0.04, kp[4], 1e-12, "offset turned with the hip");
                Check.Near(j[14], kp[5], 1e-12, "offset turned with the hip (z)");
            }
            var badOff = new[] { new KeypointDesc { Name = "k", Attach = new[] { AttachTerm.ToJointOffset(4, new[] { double.NaN, 0, 0 }) } } };
            Check.Throws(ErrorCode.InvalidArgument, () => Layout.Custom("bad", badOff, null), "NaN offset");
        }

        public static void RigsAndTriangulation()
        {
            Camera[] cams = RingCameras();
            using (Rig rig = Rig.FromCameras(cams))
            {
                Check.Equal(4, rig.NumCameras, "cameras");
                Camera c2 = rig.GetCamera(2);
                Check.Equal("cam02", c2.Name, "name");
                Check.Near(900, c2.Fx, 0, "fx");
                Check.Equal(2, rig.FindCamera("cam02"), "find");
                Check.Throws(ErrorCode.NotFound, () => rig.FindCamera("nope"), "no camera");
                double[] px = rig.Project(1, new[] { 0.0, 0.0, 0.0 });
                Check.Near(640, px[0], 1e-9, "principal point u");
                Check.Near(360, px[1], 1e-9, "principal point v");

                string path = Path.Combine(Path.GetTempPath(), "mvfit-cs-rig-" + System.Diagnostics.Process.GetCurrentProcess().Id + ".toml");
                rig.Save(path);
                using (Rig back = Rig.Load(path))
                {
                    Check.Equal(4, back.NumCameras, "reloaded");
                    for (int k = 0; k < 3; k++)
                        Check.Near(rig.GetCamera(3).Translation[k], back.GetCamera(3).Translation[k], 1e-9, "translation");
                }
                File.Delete(path);

                double[] joints = ModelTests.Shared.Joints(new BodyParams());
                double[] obs = Observe(rig, joints, 0.9);
                for (int v = 1; v < 4; v++) obs[(v * 24 + 5) * 3 + 2] = 0;  // keypoint 5 in one view only
                Triangulation t = Triangulate.Frame(rig, obs, 4);
                Check.Equal(24, t.Count, "count");
                for (int k = 0; k < 24; k++)
                {
                    if (k == 5)
                    {
                        Check.Equal(TriStatus.Missing, t.Info[k].Status, "missing");
                        Check.True(double.IsNaN(t.Points[15]), "missing is NaN, not zero");
                        continue;
                    }
                    Check.Equal(TriStatus.Ok, t.Info[k].Status, "ok " + k);
                    Check.True(ModelTests.Dist(t.Points, k, joints, k) < 1e-6, "recovered " + k);
                    Check.Equal(4u, t.Info[k].ViewsUsed, "views");
                    Check.Equal(15ul, t.Info[k].ViewMask, "mask");
                    Check.Near(0.9, t.Info[k].Confidence, 1e-12, "confidence");
                }
                using (var tri = new Triangulator(rig))
                {
                    Triangulation u = tri.Run(obs, 4);
                    for (int k = 0; k < 24; k++)
                        if (k != 5) Check.True(ModelTests.Dist(u.Points, k, t.Points, k) < 1e-12, "triangulator");
                }
                Check.Throws(ErrorCode.Shape, () => Triangulate.Frame(rig, obs, 3), "wrong view count");
                Check.Throws(ErrorCode.Shape, () => Triangulate.Frame(rig, new double[10], 4), "ragged input");
            }
            cams[3].Name = "cam01";
            var e = Check.Throws(ErrorCode.InvalidArgument, () => Rig.FromCameras(cams), "duplicate names");
            Check.True(e.Message.Contains("cam01"), "names the camera: " + e.Message);
            Check.Throws(ErrorCode.Io, () => Rig.Load("/no/such/calib.toml"), "missing calibration");
        }
    }
}
