// Shift vectors through the C# binding: a planted offset is learned back, saved,
// loaded and applied (raw points and a fit result); bad files give their codes.
using System;
using System.IO;
using System.Runtime.InteropServices;

namespace Mvfit.Tests
{
    public static class OffsetsTests
    {
        static double[] Rotate(double[] r, double[] v)
        {
            return new[] { r[0] * v[0] + r[1] * v[1] + r[2] * v[2], r[3] * v[0] + r[4] * v[1] + r[5] * v[2],
                           r[6] * v[0] + r[7] * v[1] + r[8] * v[2] };
        }

        public static void StructLayoutsMatchC()
        {
            Type t = typeof(Offsets).Assembly.GetType("Mvfit.NativeOffsetSamples");
            Check.Equal(8 + 7 * IntPtr.Size, Marshal.SizeOf(t), "mvfit_offset_samples");
            Check.Equal(8, (int)Marshal.OffsetOf(t, "num_frames"), "num_frames offset");
            t = typeof(Offsets).Assembly.GetType("Mvfit.NativeOffsetInfo");
            Check.Equal(8 + IntPtr.Size, (int)Marshal.OffsetOf(t, "offset"), "offset offset");
            Check.Equal(56 + IntPtr.Size, Marshal.SizeOf(t), "mvfit_offset_info");
            Check.Equal(8, (int)Marshal.OffsetOf(typeof(Offsets).Assembly.GetType("Mvfit.NativeLearnOptions"), "min_samples"),
                        "min_samples offset");
        }

        public static void PlantedOffsetLearnedAndApplied()
        {
            Model m = ModelTests.Shared;
            var d = new[] { 0.03, -0.06, 0.01 };
            var rnd = new Random(4);
            var frames = new OffsetFrame[14];
            for (int f = 0; f < frames.Length; f++)
            {
                var p = new BodyParams();
                for (int i = 0; i < 72; i++) p.Pose[i] = (rnd.NextDouble() * 2 - 1) * (i < 3 ? 1.5 : 0.4);
                double[] j = m.Joints(p);
                double[] w = Rotate(Rotation.ToMatrix(new[] { p.Pose[0], p.Pose[1], p.Pose[2] }), d);
                frames[f] = new OffsetFrame
                {
                    Pose = p.Pose, Points = j,
                    Truth = new[] { j[3] + w[0], j[4] + w[1], j[5] + w[2], double.NaN, double.NaN, double.NaN }
                };
            }
            using (var map = JointMap.Create("t", new[] { "hip", "mid" }, new[] { "joint:left_hip", "joint:left_hip" },
                                             new[] { null, "joint:right_hip" }))
            using (var off = Offsets.Learn(m, null, map, new[] { "hip", "mid" }, frames, new LearnOptions { Note = "planted" }))
            {
                Check.Equal(2, map.TruthNames.Length, "entries");
                Check.Equal(1, off.Count, "the midpoint learns nothing");
                OffsetInfo e = off.Get(0);
                Check.Equal("joint:left_hip", e.Point, "point");
                Check.Equal(0, e.FrameJoint, "the pelvis frame");
                Check.Equal(14L, e.Samples, "samples");
                for (int c = 0; c < 3; c++) Check.Near(d[c], e.Offset[c], 1e-12, "offset");
                Check.True(e.RmsAfter < 1e-12, "exact samples");
                string path = Path.Combine(Path.GetTempPath(), "mvfit_cs_offsets_" + Environment.TickCount + ".json");
                off.Save(path);
                using (var back = Offsets.Load(path))
                {
                    File.Delete(path);
                    Check.Equal("", back.LayoutName, "no layout needed");
                    double[] moved = back.Apply(m, null, frames[2].Pose, frames[2].Points);
                    for (int c = 0; c < 3; c++) Check.Near(frames[2].Truth[c], moved[3 + c], 1e-12, "hip on the truth");
                    Check.Equal(frames[2].Points[6], moved[6], "the right hip is not moved");
                    using (var fitter = new Fitter(m))
                    using (FitResult r = fitter.Fit3D(frames[0].Points))
                    {
                        double[] got = r.PointsWithOffsets(back, null);
                        double[] want = back.Apply(m, null, r.Params.Pose, r.Joints());
                        Check.Equal(72, got.Length, "24 joints");
                        for (int i = 0; i < 72; i++) Check.Near(want[i], got[i], 1e-12, "result with offsets");
                    }
                }
            }
        }

        static double[] MatMul(double[] a, double[] b)
        {
            var m = new double[9];
            for (int r = 0; r < 3; r++)
                for (int c = 0; c < 3; c++)
                    for (int k = 0; k < 3; k++) m[3 * r + c] += a[3 * r + k] * b[3 * k + c];
            return m;
        }

        /// <summary>The world rotation of joint j's frame: local rotations chained from the root.</summary>
        static double[] WorldRotation(int[] parents, double[] pose, int j)
        {
            double[] local = Rotation.ToMatrix(new[] { pose[3 * j], pose[3 * j + 1], pose[3 * j + 2] });
            return parents[j] < 0 ? local : MatMul(WorldRotation(parents, pose, parents[j]), local);
        }

        /// <summary>The 52-joint SMPL-H (ctest's whole_body_hands fixture): an offset planted on a
        /// finger joint (left_index3, joint 24) in its frame joint's axes (the left wrist, 20) is
        /// learned back from 3J pose values per frame and applied.</summary>
        public static void LearnedOnAnySkeleton()
        {
            Model m = WholeBodyTests.SmplH();
            if (m == null) return;
            using (m)
            {
                int[] parents = m.JointParents();
                var d = new[] { 0.005, -0.002, 0.003 };
                var rnd = new Random(5);
                var frames = new OffsetFrame[12];
                for (int f = 0; f < frames.Length; f++)
                {
                    var p = new BodyParams(m);
                    for (int i = 0; i < p.Pose.Length; i++) p.Pose[i] = (rnd.NextDouble() * 2 - 1) * (i < 3 ? 1.5 : 0.4);
                    double[] j = m.Joints(p);
                    double[] r = WorldRotation(parents, p.Pose, 20);
                    var truth = new double[3];
                    for (int c = 0; c < 3; c++) truth[c] = j[3 * 24 + c] + r[3 * c] * d[0] + r[3 * c + 1] * d[1] + r[3 * c + 2] * d[2];
                    frames[f] = new OffsetFrame { Pose = p.Pose, Points = j, Truth = truth };
                }
                using (var map = JointMap.Create(null, new[] { "lindex3" }, new[] { "joint:left_index3" }))
                {
                    using (var off = Offsets.Learn(m, null, map, new[] { "lindex3" }, frames))
                    {
                        OffsetInfo e = off.Get(0);
                        Check.Equal("joint:left_index3", e.Point, "point");
                        Check.Equal(20, e.FrameJoint, "the left wrist's frame");
                        Check.Equal(12L, e.Samples, "samples");
                        for (int c = 0; c < 3; c++) Check.Near(d[c], e.Offset[c], 1e-12, "the planted offset");
                        double[] moved = off.Apply(m, null, frames[4].Pose, frames[4].Points);
                        for (int i = 0; i < moved.Length; i++)
                            Check.Near(i / 3 == 24 ? frames[4].Truth[i % 3] : frames[4].Points[i], moved[i], 1e-12, "applied " + i);
                    }
                    // SMPL's 72 pose values for this model: refused, naming the count expected.
                    frames[0].Pose = new double[72];
                    try
                    {
                        Offsets.Learn(m, null, map, new[] { "lindex3" }, frames).Dispose();
                        throw new CheckFailed("72 pose values on a 52-joint model: nothing thrown");
                    }
                    catch (ArgumentException ex) { Check.True(ex.Message.Contains("156 pose values"), ex.Message); }
                }
            }
        }

        public static void BadInputs()
        {
            string dir = Path.Combine(Path.GetTempPath(), "mvfit_cs_offsets_bad_" + Environment.TickCount);
            Directory.CreateDirectory(dir);
            try
            {
                Check.Throws(ErrorCode.Io, () => Truth.Load(Path.Combine(dir, "absent.json")), "missing file");
                File.WriteAllText(Path.Combine(dir, "cut.json"), "{\"joints\": [\"a\"], \"units\": \"m\", \"frames\": [{\"0\": [[1,");
                Check.Throws(ErrorCode.Truncated, () => Truth.Load(Path.Combine(dir, "cut.json")), "truncated");
                File.WriteAllText(Path.Combine(dir, "nan.csv"), "frame,joint,x,y,z\n0,a,nan,0,0\n");
                Check.Throws(ErrorCode.NonFinite, () => Truth.Load(Path.Combine(dir, "nan.csv")), "NaN");
                File.WriteAllText(Path.Combine(dir, "ok.csv"), "frame,person,joint,x,y,z\n4,p,a,1,2,3\n");
                using (Truth t = Truth.Load(Path.Combine(dir, "ok.csv")))
                {
                    long first, end;
                    string up;
                    t.Frames(out first, out end, out up);
                    Check.True(first == 4 && end == 5 && up == "", "frames");
                    Check.Equal("p", t.PersonIds[0], "person");
                    Check.Equal(2.0, t.Points(4, "p")[1], "point");
                    Check.True(double.IsNaN(t.Points(3, "p")[0]), "outside the take");
                    Check.Throws(ErrorCode.NotFound, () => t.Points(4, "q"), "unknown person");
                }
            }
            finally
            {
                Directory.Delete(dir, true);
            }
            Check.Throws(ErrorCode.NotFound, () => JointMap.Builtin("nope"), "unknown map");
            Check.True(Array.IndexOf(JointMap.BuiltinNames(), "shelf") >= 0, "built-in names");
            using (var map = JointMap.Builtin("shelf_body25"))
            using (var b25b = Layout.Builtin("BODY_25B"))
            {
                MvfitException e = Check.Throws(ErrorCode.NotFound, () => map.Points(b25b, new double[3 * 49]), "no Neck");
                Check.True(e.Message.Contains("Neck"), "names the keypoint");
            }
            Check.Throws(ErrorCode.InvalidArgument, () => JointMap.Create(null, new[] { "a" }, new[] { "bone:x" }), "bad point");
            using (var map = JointMap.Create(null, new[] { "a" }, new[] { "joint:neck" }))
            {
                var frames = new[] { new OffsetFrame { Points = new double[72], Truth = new[] { double.NaN, double.NaN, double.NaN } } };
                Check.Throws(ErrorCode.NoData, () => Offsets.Learn(ModelTests.Shared, null, map, new[] { "a" }, frames), "nothing paired");
            }
        }

        public static void ShelfTruthLoads()
        {
            string path = SharedData.Find("shelf/ground_truth.json", "Shelf ground truth");
            if (path == null) return;
            using (Truth t = Truth.Load(path))
            {
                Check.Equal(15, t.JointNames.Length, "joints");
                Check.Equal("pelvis", t.JointNames[14], "pelvis last");
                double[] p = t.Points(0, "0");
                for (int c = 0; c < 3; c++) Check.Near(0.5 * (p[6 + c] + p[9 + c]), p[42 + c], 1e-6, "pelvis = mid-hips");
            }
        }
    }
}
