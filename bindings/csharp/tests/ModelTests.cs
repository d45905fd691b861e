// The body model: counts, forward properties, errors, sharing across threads.
using System;
using System.IO;
using System.Threading;

namespace Mvfit.Tests
{
    public static class ModelTests
    {
        static Model shared;
        internal static Model Shared { get { return shared ?? (shared = Model.Default()); } }

        internal static double Dist(double[] a, int i, double[] b, int j)
        {
            double s = 0;
            for (int c = 0; c < 3; c++) s += (a[3 * i + c] - b[3 * j + c]) * (a[3 * i + c] - b[3 * j + c]);
            return Math.Sqrt(s);
        }

        internal static double[] SomePose(int seed)
        {
            var r = new Random(seed);
            var p = new double[72];
            for (int i = 0; i < 72; i++) p[i] = (r.NextDouble() - 0.5) * 1.2;
            return p;
        }

        public static void DefaultCounts()
        {
            Model m = Shared;
            Check.Equal("makehuman", m.Name, "name");
            Check.Equal(24, m.JointCount, "joints");
            Check.Equal(10, m.NumBetas, "betas");
            Check.True(m.NumVertices > 1000, "a few thousand vertices: " + m.NumVertices);
            Check.True(m.NumLandmarks >= 11, "landmarks: " + m.NumLandmarks);
            ModelInfo info = m.Info;
            Check.Equal(m.NumVertices, info.NumVertices, "info vertices");
            Check.Equal(m.NumFaces, info.NumFaces, "info faces");
            Check.Equal(72, info.NumPoseParams, "pose params");
            Check.Equal(0, info.HasPoseCorrectives, "no pose correctives");
            Check.True(info.RestHeight > 1.6 && info.RestHeight < 1.8, "height " + info.RestHeight);
            int[] f = m.Faces();
            Check.Equal(3 * m.NumFaces, f.Length, "faces");
            foreach (int v in f) Check.True(v >= 0 && v < m.NumVertices, "face index in range");
            int[] parents = m.Parents();
            int[] anyParents = m.JointParents();
            Check.Equal(parents.Length, anyParents.Length, "the any-skeleton parents");
            for (int j = 0; j < parents.Length; j++) Check.Equal(parents[j], anyParents[j], "the same parents");
            Check.Equal(-1, parents[0], "root");
            for (int j = 1; j < 24; j++) Check.True(parents[j] >= 0 && parents[j] < j, "SMPL order");
            Check.Equal("pelvis", m.JointName(0), "joint 0");
            Check.Equal(1, m.FindJoint("left_hip"), "left_hip");
            int nose = m.FindLandmark("nose");
            Check.Equal("nose", m.LandmarkName(nose), "nose name");
            Check.True(m.LandmarkVertex(nose) < m.NumVertices, "nose vertex");
        }

        public static void ZeroPoseIsRest()
        {
            Model m = Shared;
            ModelInfo info = m.Info;
            double[] v = m.Vertices(new BodyParams());
            for (int c = 0; c < 3; c++)
            {
                double lo = double.PositiveInfinity, hi = double.NegativeInfinity;
                for (int i = 0; i < v.Length / 3; i++) { lo = Math.Min(lo, v[3 * i + c]); hi = Math.Max(hi, v[3 * i + c]); }
                Check.Near(info.RestMin[c], lo, 1e-9, "rest min " + c);
                Check.Near(info.RestMax[c], hi, 1e-9, "rest max " + c);
            }
            double[] rest = m.Joints(new BodyParams());
            var both = new double[v.Length];
            var j2 = new double[72];
            m.Forward(new BodyParams(), both, j2);
            for (int j = 0; j < 24; j++) Check.True(Dist(rest, j, j2, j) < 1e-12, "joints path = full path");
        }

        public static void PoseKeepsBonesTranslationShifts()
        {
            Model m = Shared;
            int[] parents = m.Parents();
            double[] rest = m.Joints(new BodyParams());
            var p = new BodyParams { Pose = SomePose(3) };
            double[] posed = m.Joints(p);
            for (int j = 1; j < 24; j++)
                Check.Near(Dist(rest, j, rest, parents[j]), Dist(posed, j, posed, parents[j]), 1e-9, "bone " + j);
            Check.True(Dist(rest, 20, posed, 20) > 0.05, "the pose moves the wrist");
            var moved = m.Joints(new BodyParams { Pose = p.Pose, Trans = new[] { 0.3, -1.25, 2.0 } });
            for (int j = 0; j < 24; j++)
                for (int c = 0; c < 3; c++)
                    Check.Near(posed[3 * j + c] + new[] { 0.3, -1.25, 2.0 }[c], moved[3 * j + c], 1e-12, "translation");
        }

        public static void ErrorPaths()
        {
            var e = Check.Throws(ErrorCode.Io, () => Model.Load("/nonexistent/dir/model.npz"), "missing file");
            Check.True(e.Message.Contains("/nonexistent/dir/model.npz"), "message names the file: " + e.Message);
            string junk = Path.Combine(Path.GetTempPath(), "mvfit-cs-junk-" + System.Diagnostics.Process.GetCurrentProcess().Id + ".npz");
            File.WriteAllText(junk, "this is not a zip archive at all, just text");
            Check.Throws(ErrorCode.Format, () => Model.Load(junk), "not an npz");
            File.Delete(junk);
            Model m = Shared;
            Check.Throws(ErrorCode.InvalidArgument, () => m.Joints(new BodyParams { Betas = new double[11] }), "11 betas");
            var nan = new BodyParams();
            nan.Pose[5] = double.NaN;
            Check.Throws(ErrorCode.NonFinite, () => m.Joints(nan), "NaN pose");
            Check.Throws(ErrorCode.NotFound, () => m.FindLandmark("tail"), "no tail");
            Check.Throws(ErrorCode.BufferSize, () => m.Forward(new BodyParams(), new double[30], null), "small buffer");
        }

        public static void SaveReload()
        {
            Model m = Shared;
            string path = Path.Combine(Path.GetTempPath(), "mvfit-cs-" + System.Diagnostics.Process.GetCurrentProcess().Id + ".npz");
            m.SaveNpz(path);
            using (Model back = Model.Load(path))
            {
                File.Delete(path);
                Check.Equal(m.NumVertices, back.NumVertices, "vertices");
                Check.Equal(m.NumLandmarks, back.NumLandmarks, "landmarks");
                var p = new BodyParams { Betas = new[] { 1.0, -0.5 }, Pose = SomePose(5) };
                double[] a = m.Joints(p), b = back.Joints(p);
                for (int j = 0; j < 24; j++) Check.True(Dist(a, j, b, j) < 1e-12, "same joints");
            }
        }

        public static void SharedAcrossThreads()
        {
            Model m = Shared;
            var expected = new double[4][];
            var got = new double[4][];
            for (int i = 0; i < 4; i++) expected[i] = m.Joints(new BodyParams { Pose = SomePose(10 + i) });
            var threads = new Thread[4];
            for (int i = 0; i < 4; i++)
            {
                int t = i;
                threads[i] = new Thread(() =>
                {
                    for (int r = 0; r < 20; r++) got[t] = m.Joints(new BodyParams { Pose = SomePose(10 + t) });
                });
                threads[i].Start();
            }
            foreach (var t in threads) t.Join();
            for (int i = 0; i < 4; i++)
                for (int k = 0; k < 72; k++) Check.Equal(expected[i][k], got[i][k], "thread " + i);
        }
    }
}
