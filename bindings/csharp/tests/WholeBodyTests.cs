// Models of any skeleton and whole-body layouts: a 52-joint SMPL-H-shaped model
// (the default body with finger joints, written by tests/whole_body/make_hands.py
// in ctest's whole_body_hands fixture, path in MVFIT_TEST_SMPLH), the layouts'
// parts and MMPose files.
using System;
using System.Globalization;
using System.IO;
using System.Linq;
using System.Runtime.InteropServices;
using System.Text;

namespace Mvfit.Tests
{
    public static class WholeBodyTests
    {
        // The C API directly (mvfit_keypoint_read_options, keypoints.h), to compare with the binding.
        [StructLayout(LayoutKind.Sequential)]
        struct ReadOptions
        {
            public uint version;
            public int format;
            public uint num_keypoints, reserved_;
            public IntPtr layout;
        }
        [DllImport("mvfit")] static extern int mvfit_keypoint_read_options_init(ref ReadOptions o, uint version);
        [DllImport("mvfit")] static extern int mvfit_keypoints_read_file([Out] double[] o, UIntPtr capacity,
            out uint people, out uint keypoints, byte[] path, ref ReadOptions opts);

        /// <summary>The fixture's model, or null (the suite reported Skipped) outside ctest.</summary>
        internal static Model SmplH()
        {
            string p = Environment.GetEnvironmentVariable("MVFIT_TEST_SMPLH");
            if (string.IsNullOrEmpty(p))
            {
                Console.WriteLine("     SKIP: MVFIT_TEST_SMPLH is not set (ctest sets it)");
                string marker = Environment.GetEnvironmentVariable("MVFIT_SKIP_MARKER");
                if (!string.IsNullOrEmpty(marker)) File.AppendAllText(marker, "C#: MVFIT_TEST_SMPLH is not set\n");
                return null;
            }
            return Model.Load(p);
        }

        /// <summary>Body turned, elbows bent, fingers curled (SMPL-H: 22-36 left hand, 37-51 right).</summary>
        static BodyParams Truth(Model m)
        {
            var p = new BodyParams(m) { Betas = new[] { 0.5, -0.3 }, Trans = new[] { 0.03, 0.01, -0.05 } };
            Action<int, double, double, double> set = (j, x, y, z) => { p.Pose[3 * j] = x; p.Pose[3 * j + 1] = y; p.Pose[3 * j + 2] = z; };
            set(0, 0.1, 0.5, 0); set(16, 0, 0, -0.9); set(17, 0, 0, 0.9); set(18, 0, -0.7, 0); set(19, 0, 0.6, 0);
            for (int f = 22; f < m.JointCount; f++) set(f, 0, 0, f < 37 ? -0.3 : 0.3);
            return p;
        }

        static double MaxDist(double[] a, double[] b)
        {
            double worst = 0;
            for (int j = 0; j < a.Length / 3; j++) worst = Math.Max(worst, ModelTests.Dist(a, j, b, j));
            return worst;
        }

        /// <summary>make_hands.py's SMPL-X with SMPL-X's own face embedding (--official): face
        /// points inside triangles; the default body's landmarks are vertices.</summary>
        public static void LandmarksReportTheirTriangles()
        {
            string p = Environment.GetEnvironmentVariable("MVFIT_TEST_SMPLH");
            if (string.IsNullOrEmpty(p)) return;  // SmplH() has reported the skip
            using (Model m = Model.Load(Path.Combine(Path.GetDirectoryName(p), "smplx_face_official.npz")))
            {
                int i = m.FindLandmark("face_40");
                int[] v;
                double[] w;
                m.LandmarkTriangle(i, out v, out w);
                Check.True(Math.Abs(w[0] + w[1] + w[2] - 1.0) < 1e-12 && w[1] > 0 && w[2] > 0, "barycentric weights");
                int h = 0;
                for (int c = 1; c < 3; ++c) if (w[c] > w[h]) h = c;
                Check.Equal(v[h], m.LandmarkVertex(i), "the heaviest vertex stands for it");
                Check.Throws(ErrorCode.InvalidArgument, () => m.LandmarkTriangle(m.NumLandmarks, out v, out w), "index past the end");
            }
            using (Model d = Model.Default())
            {
                int i = d.FindLandmark("nose");
                int[] v;
                double[] w;
                d.LandmarkTriangle(i, out v, out w);
                int n = d.LandmarkVertex(i);
                Check.True(v[0] == n && v[1] == n && v[2] == n && w[0] == 1.0 && w[1] == 0.0 && w[2] == 0.0, "a vertex landmark");
            }
        }

        /// <summary>make_hands.py's SMPL-X with a face (the whole_body_face fixture, beside
        /// the SMPL-H): 10 expression directions; a fit without face keypoints reports the
        /// neutral face (10 zeros).</summary>
        public static void AnSmplxFaceModelReportsItsExpression()
        {
            string p = Environment.GetEnvironmentVariable("MVFIT_TEST_SMPLH");
            if (string.IsNullOrEmpty(p)) return;  // SmplH() has reported the skip
            using (Model m = Model.Load(Path.Combine(Path.GetDirectoryName(p), "smplx_face.npz")))
            {
                Check.Equal(55, m.JointCount, "joints");
                Check.Equal(10, m.NumExpression, "expression directions");
                double[] target = m.Joints(Truth(m));
                using (Rig rig = Rig.FromCameras(CameraTests.RingCameras()))
                using (var f = new Fitter(m))
                using (FitResult r = f.Fit2D(rig, CameraTests.Observe(rig, target, 0.9), 4))
                {
                    double[] e = r.Expression();
                    Check.Equal(10, e.Length, "expression values");
                    foreach (double v in e) Check.True(v == 0.0, "the neutral face: " + v);
                }
            }
        }

        public static void A52JointModelFitsAndReportsEveryJoint()
        {
            Model m = SmplH();
            if (m == null) return;
            using (m)
            {
                Check.Equal(52, m.JointCount, "joints");
                Check.Equal(156, m.PoseParamCount, "pose values");
                Check.Equal(52, m.JointParents().Length, "parents");
                double[] target = m.Joints(Truth(m));
                Check.Equal(156, target.Length, "model joints");
                using (Rig rig = Rig.FromCameras(CameraTests.RingCameras()))
                using (var f = new Fitter(m))
                {
                    Check.Equal(52, f.NumKeypoints, "the model's joints until a layout is set");
                    using (FitResult r = f.Fit2D(rig, CameraTests.Observe(rig, target, 0.9), 4))
                    {
                        Check.Equal(156, r.Pose().Length, "pose");
                        Check.Equal(0, m.NumExpression, "SMPL-H: no expression directions");
                        Check.Equal(0, r.Expression().Length, "SMPL-H: no expression");
                        BodyParams fitted = r.ModelParams();
                        Check.Equal(156, fitted.Pose.Length, "ModelParams pose");
                        double[] joints = r.Joints();
                        Check.Equal(156, joints.Length, "result joints");
                        // The result's joints are the model at the fitted parameters: the
                        // same LBS on the same doubles, so only rounding may differ.
                        double worst = MaxDist(joints, m.Joints(fitted));
                        Check.True(worst < 1e-9, "fit joints vs model at the fitted pose: " + worst + " m");
                        var verts = new double[3 * m.NumVertices];
                        var again = new double[156];
                        m.Forward(fitted, verts, again);
                        Check.True(MaxDist(joints, again) < 1e-9, "Forward's joints");
                        // Noise-free, 4 views: 0.42 mm achieved (the priors' pull); 2 mm allowed.
                        double err = 0;
                        for (int j = 0; j < 52; j++) err += ModelTests.Dist(joints, j, target, j) / 52;
                        Console.WriteLine("     52 joints: fit vs model " + worst + " m, MPJPE " + (err * 1e3).ToString("F2") + " mm");
                        Check.True(err < 0.002, "MPJPE " + err + " m");

                        // The 0.x fixed-size calls refuse the model with the library's message.
                        BodyParams ignored;
                        MvfitException e = Check.Throws(ErrorCode.BufferSize, () => ignored = r.Params, "Params");
                        Check.True(e.Message.Contains("156"), "Params message: " + e.Message);
                        double[] rh, th, poses;
                        Check.Throws(ErrorCode.BufferSize, () => r.EasyMocap(out rh, out th, out poses), "EasyMocap");
                        Check.Throws(ErrorCode.BufferSize, () => m.Parents(), "Parents");
                        ArgumentException a = ThrowsArgument(() => m.Joints(new BodyParams()), "SMPL's 72 values");
                        Check.True(a.Message.Contains("52 joints") && a.Message.Contains("156"), "message: " + a.Message);
                        using (var l = Layout.Builtin("BODY_25"))
                            ThrowsArgument(() => l.KeypointsOn(m, new BodyParams()), "KeypointsOn with 72 values");
                        Check.Equal(75, Layout.Builtin("BODY_25").KeypointsOn(m, fitted).Length, "KeypointsOn with 156 values");

                        // glTF: 3J values per frame.
                        string glb = Path.Combine(Path.GetTempPath(), "mvfit-cs-hands-" + Environment.TickCount + ".glb");
                        Export.Glb(glb, m, fitted.Betas, fitted.Pose.Concat(fitted.Pose).ToArray(),
                                   fitted.Trans.Concat(fitted.Trans).ToArray());
                        Check.True(new FileInfo(glb).Length > 0, "glb written");
                        File.Delete(glb);
                        ThrowsArgument(() => Export.Glb(glb, m, null, new double[72], new double[3]), "glb with 72 values");
                    }
                }
            }
        }

        static ArgumentException ThrowsArgument(Action f, string what)
        {
            try { f(); }
            catch (ArgumentException e) { return e; }
            throw new CheckFailed(what + ": expected ArgumentException, nothing thrown");
        }

        public static void WholeBodyLayoutsMarkTheirParts()
        {
            using (var l = Layout.Builtin("BODY_25_HANDS_FACE"))
            {
                KeypointPart[] p = l.Parts();
                Check.Equal(137, p.Length, "BODY_25_HANDS_FACE keypoints");
                // OpenPose's order: 25 body points, left hand, right hand, face.
                for (int i = 0; i < 137; i++)
                {
                    KeypointPart want = i < 25 ? KeypointPart.Body : i < 46 ? KeypointPart.LeftHand
                                      : i < 67 ? KeypointPart.RightHand : KeypointPart.Face;
                    Check.Equal(want, p[i], "part of keypoint " + i);
                }
            }
            foreach (string name in new[] { "COCO_WHOLEBODY_133", "HALPE_136" })
                using (var l = Layout.Builtin(name))
                {
                    KeypointPart[] p = l.Parts();
                    Check.Equal(21, p.Count(x => x == KeypointPart.LeftHand), name + " left hand");
                    Check.Equal(21, p.Count(x => x == KeypointPart.RightHand), name + " right hand");
                    Check.Equal(68, p.Count(x => x == KeypointPart.Face), name + " face");
                }
            using (var l = Layout.Builtin("BODY_25"))
                Check.True(l.Parts().All(x => x == KeypointPart.Body), "BODY_25 is all body");
        }

        /// <summary>An MMPose prediction file: a list of instances, [person][k][x, y, score].</summary>
        static string MmPoseJson(double[][] people, int k)
        {
            var sb = new StringBuilder("[");
            for (int p = 0; p < people.Length; p++)
            {
                var xy = new string[k];
                var sc = new string[k];
                for (int i = 0; i < k; i++)
                {
                    xy[i] = "[" + people[p][3 * i].ToString("R", CultureInfo.InvariantCulture) + "," +
                            people[p][3 * i + 1].ToString("R", CultureInfo.InvariantCulture) + "]";
                    sc[i] = people[p][3 * i + 2].ToString("R", CultureInfo.InvariantCulture);
                }
                sb.Append(p > 0 ? "," : "").Append("{\"keypoints\":[").Append(string.Join(",", xy))
                  .Append("],\"keypoint_scores\":[").Append(string.Join(",", sc)).Append("],\"bbox\":[[0,0,10,10]]}");
            }
            return sb.Append("]").ToString();
        }

        public static void MmPoseFilesReadAsThroughTheCApi()
        {
            const int k = 26;
            var people = new double[2][];
            for (int p = 0; p < 2; p++)
            {
                people[p] = new double[3 * k];
                for (int i = 0; i < k; i++)
                {
                    people[p][3 * i] = 100.5 + i + 300 * p;
                    people[p][3 * i + 1] = 50.25 + 2 * i;
                    people[p][3 * i + 2] = 0.5 + 0.01 * i;
                }
            }
            string dir = Path.Combine(Path.GetTempPath(), "mvfit-cs-mmpose-" + Environment.TickCount);
            string cam = Path.Combine(dir, "cam0");
            Directory.CreateDirectory(cam);
            try
            {
                string file = Path.Combine(cam, "frame_000007.json");
                File.WriteAllText(file, MmPoseJson(people, k));
                File.WriteAllText(Path.Combine(cam, "frame_000008.json"), MmPoseJson(new[] { people[0] }, k));
                int np, nk;
                double[] read = KeypointSequence.ReadFile(file, KeypointFormat.MmPose, out np, out nk);
                Check.Equal(2, np, "people");
                Check.Equal(k, nk, "keypoints");
                Check.True(read.SequenceEqual(people[0].Concat(people[1])), "the values written");
                Check.True(KeypointSequence.ReadFile(file, out np, out nk).SequenceEqual(read), "detected as MMPose");

                // The C API directly.
                var o = new ReadOptions();
                Check.Equal(0, mvfit_keypoint_read_options_init(ref o, 1), "options init");
                o.format = 3;  // MVFIT_KEYPOINTS_MMPOSE
                var raw = new double[2 * 3 * k];
                uint rp, rk;
                Check.Equal(0, mvfit_keypoints_read_file(raw, new UIntPtr((uint)raw.Length), out rp, out rk,
                                                         Encoding.UTF8.GetBytes(file + "\0"), ref o), "C read");
                Check.True(rp == 2 && rk == k && raw.SequenceEqual(read), "same keypoints as the C API");

                using (KeypointSequence s = KeypointSequence.Read(new[] { cam }, KeypointFormat.MmPose))
                {
                    Check.Equal(2, s.NumFrames, "frames of the folder");
                    Check.Equal(k, s.NumKeypoints, "sequence keypoints");
                }
                string op = Path.Combine(dir, "openpose.json");
                File.WriteAllText(op, "{\"people\":[{\"pose_keypoints_2d\":[1,2,0.5]}]}");
                try
                {
                    KeypointSequence.ReadFile(op, KeypointFormat.MmPose, out np, out nk);
                    throw new CheckFailed("an OpenPose file read as MMPose: no error");
                }
                catch (MvfitException) { }
            }
            finally
            {
                Directory.Delete(dir, true);
            }
        }
    }
}
