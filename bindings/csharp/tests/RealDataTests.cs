// Keypoint files, logging, and the Pose2Sim demo end to end (skipped when
// ../shared/data is absent).
using System;
using System.Collections.Generic;
using System.IO;

namespace Mvfit.Tests
{
    public static class RealDataTests
    {
        public static void KeypointFile()
        {
            string path = Path.Combine(Path.GetTempPath(), "mvfit-cs-kp-" + System.Diagnostics.Process.GetCurrentProcess().Id + ".json");
            File.WriteAllText(path, "{\"people\": [{\"pose_keypoints_2d\": [1, 2, 0.5, 3, 4, 0.9]}, {\"pose_keypoints_2d\": [5, 6, 0.1, 7, 8, 0.2]}]}");
            int people, k;
            double[] d = KeypointSequence.ReadFile(path, out people, out k);
            Check.Equal(2, people, "people");
            Check.Equal(2, k, "keypoints");
            Check.Equal(7.0, d[9], "person 1 keypoint 1 x");
            File.WriteAllText(path, "{\"people\": [{\"pose_keypoints_2d\": [1, 2");
            var e = Check.Throws(ErrorCode.Truncated, () => KeypointSequence.ReadFile(path, out people, out k), "truncated");
            Check.True(e.Message.Contains(Path.GetFileName(path)), "names the file: " + e.Message);
            File.Delete(path);
        }

        public static void ExportMeshAndGlb()
        {
            Model m = ModelTests.Shared;
            string dir = Path.GetTempPath(), id = System.Diagnostics.Process.GetCurrentProcess().Id.ToString();
            string obj = Path.Combine(dir, "mvfit-cs-" + id + ".obj"), glb = Path.Combine(dir, "mvfit-cs-" + id + ".glb");
            Export.Mesh(obj, MeshFormat.Obj, m.Vertices(new BodyParams()), m.Faces());
            int v = 0, f = 0;
            foreach (string line in File.ReadAllLines(obj)) { if (line.StartsWith("v ")) v++; else if (line.StartsWith("f ")) f++; }
            File.Delete(obj);
            Check.Equal(m.NumVertices, v, "OBJ vertices");
            Check.Equal(m.NumFaces, f, "OBJ faces");
            var poses = new double[2 * 72];
            poses[72 + 3 * 18 + 1] = -1.0;
            Export.Glb(glb, m, new[] { 0.5 }, poses, new double[6]);
            byte[] b = File.ReadAllBytes(glb);
            File.Delete(glb);
            Check.Equal("glTF", System.Text.Encoding.ASCII.GetString(b, 0, 4), "GLB magic");
            Check.Equal(b.Length, (int)BitConverter.ToUInt32(b, 8), "GLB length field");
            poses[5] = double.NaN;
            Check.Throws(ErrorCode.NonFinite, () => Export.Glb(glb, m, null, poses, new double[6]), "NaN pose");
            Check.True(!File.Exists(glb), "no file after a failed write");
        }

        public static void LogCallbackReceivesWarnings()
        {
            var got = new List<string>();
            Library.SetLogHandler((level, msg) => { lock (got) got.Add(level + ": " + msg); }, LogLevel.Warning);
            try
            {
                var kps = new[]
                {
                    new KeypointDesc { Name = "pelvis", Attach = new[] { AttachTerm.ToJoint(0) } },
                    new KeypointDesc { Name = "tail", Attach = new[] { AttachTerm.ToLandmark("tail_tip") } },
                };
                using (Layout l = Layout.Custom("tailed", kps, null))
                using (var f = new Fitter(ModelTests.Shared))
                    f.SetLayout(l);
            }
            finally
            {
                Library.SetLogHandler(null, LogLevel.Warning);
            }
            Check.True(got.Exists(m => m.StartsWith("Warning") && m.Contains("tail_tip")),
                       "a warning names the missing landmark: [" + string.Join(" | ", got.ToArray()) + "]");
        }

        public static void Pose2SimDemo()
        {
            string calib = SharedData.Find("pose2sim-demo/calibration/Calib_qualisys.toml", "Pose2Sim calibration");
            string pose = SharedData.Find("pose2sim-demo/S00_P00_T01_BalancingTrial/pose", "Pose2Sim detections");
            if (calib == null || pose == null) return;
            using (Rig rig = Rig.Load(calib))
            using (Layout layout = Layout.Builtin("BODY_25B"))
            using (KeypointSequence seq = KeypointSequence.ReadRoot(pose, layout))
            using (var fitter = new Fitter(ModelTests.Shared))
            {
                Check.Equal(4, seq.NumViews, "views");
                Check.Equal(100, seq.NumFrames, "frames");
                Check.Equal(layout.NumKeypoints, seq.NumKeypoints, "keypoints");
                fitter.SetLayout(layout);
                var dirs = new string[4];
                for (int v = 0; v < 4; v++) dirs[v] = Path.Combine(pose, seq.CameraName(v));
                using (KeypointSequence same = KeypointSequence.Read(dirs, layout))
                {
                    Check.Equal(seq.NumFrames, same.NumFrames, "Read(dirs) = ReadRoot");
                    double[] a = seq.Frame(10), b = same.Frame(10);
                    for (int i = 0; i < a.Length; i++) Check.Equal(a[i], b[i], "frame 10 value " + i);
                }
                int[] person;
                double err;
                double[] obs = seq.SelectFrame(0, rig, out person, out err);
                Check.True(err < 20, "median reprojection " + err + " px");
                using (FitResult r = fitter.Fit2D(rig, obs, 4))
                {
                    FitSummary s = r.Summary;
                    Console.WriteLine("     Pose2Sim frame 0: reprojection " + err.ToString("F1") + " px, fit MPJPE " +
                                      (s.Mpjpe * 1e3).ToString("F1") + " mm");
                    Check.True(s.Mpjpe < 0.06, "MPJPE " + s.Mpjpe);
                    double[] v = r.Vertices();
                    double lo = double.PositiveInfinity, hi = double.NegativeInfinity;
                    for (int i = 2; i < v.Length; i += 3) { lo = Math.Min(lo, v[i]); hi = Math.Max(hi, v[i]); }
                    Check.True(hi - lo > 1.4 && hi - lo < 2.1, "human height (z up): " + (hi - lo));
                }
            }
        }
    }
}
