// A small JSON reader for the tests (Debian's minimal Mono has no JSON library):
// objects -> Dictionary<string, object>, arrays -> List<object>, numbers ->
// double, strings, bools, null. Enough of RFC 8259 to read a glTF's JSON chunk.
using System;
using System.Collections.Generic;
using System.Globalization;
using System.Text;

namespace Mvfit.Tests
{
    public static class Json
    {
        public static object Parse(string s)
        {
            int i = 0;
            object v = Value(s, ref i);
            Ws(s, ref i);
            if (i != s.Length) throw new FormatException("trailing data at " + i);
            return v;
        }

        public static object Get(object o, string key)
        {
            var d = o as Dictionary<string, object>;
            object v;
            return d != null && d.TryGetValue(key, out v) ? v : null;
        }

        public static List<object> Arr(object o) { return o as List<object> ?? new List<object>(); }

        static void Ws(string s, ref int i)
        {
            while (i < s.Length && (s[i] == ' ' || s[i] == '\t' || s[i] == '\n' || s[i] == '\r')) i++;
        }

        static void Eat(string s, ref int i, string lit)
        {
            if (string.CompareOrdinal(s, i, lit, 0, lit.Length) != 0) throw new FormatException("expected " + lit + " at " + i);
            i += lit.Length;
        }

        static object Value(string s, ref int i)
        {
            Ws(s, ref i);
            if (i >= s.Length) throw new FormatException("unexpected end");
            char c = s[i];
            if (c == '{')
            {
                i++;
                var d = new Dictionary<string, object>();
                Ws(s, ref i);
                if (i < s.Length && s[i] == '}') { i++; return d; }
                while (true)
                {
                    Ws(s, ref i);
                    string k = Str(s, ref i);
                    Ws(s, ref i);
                    Eat(s, ref i, ":");
                    d.Add(k, Value(s, ref i));  // a duplicate key throws
                    Ws(s, ref i);
                    if (i < s.Length && s[i] == ',') { i++; continue; }
                    Eat(s, ref i, "}");
                    return d;
                }
            }
            if (c == '[')
            {
                i++;
                var l = new List<object>();
                Ws(s, ref i);
                if (i < s.Length && s[i] == ']') { i++; return l; }
                while (true)
                {
                    l.Add(Value(s, ref i));
                    Ws(s, ref i);
                    if (i < s.Length && s[i] == ',') { i++; continue; }
                    Eat(s, ref i, "]");
                    return l;
                }
            }
            if (c == '"') return Str(s, ref i);
            if (c == 't') { Eat(s, ref i, "true"); return true; }
            if (c == 'f') { Eat(s, ref i, "false"); return false; }
            if (c == 'n') { Eat(s, ref i, "null"); return null; }
            int start = i;
            while (i < s.Length && "+-.eE0123456789".IndexOf(s[i]) >= 0) i++;
            return double.Parse(s.Substring(start, i - start), NumberStyles.Float, CultureInfo.InvariantCulture);
        }

        static string Str(string s, ref int i)
        {
            Eat(s, ref i, "\"");
            var b = new StringBuilder();
            while (true)
            {
                if (i >= s.Length) throw new FormatException("unterminated string");
                char c = s[i++];
                if (c == '"') return b.ToString();
                if (c != '\\') { b.Append(c); continue; }
                char e = s[i++];
                switch (e)
                {
                    case '"': b.Append('"'); break;
                    case '\\': b.Append('\\'); break;
                    case '/': b.Append('/'); break;
                    case 'b': b.Append('\b'); break;
                    case 'f': b.Append('\f'); break;
                    case 'n': b.Append('\n'); break;
                    case 'r': b.Append('\r'); break;
                    case 't': b.Append('\t'); break;
                    case 'u': b.Append((char)Convert.ToInt32(s.Substring(i, 4), 16)); i += 4; break;
                    default: throw new FormatException("bad escape at " + i);
                }
            }
        }

        /// <summary>Checks a .glb's container (magic, version 2, length, a JSON then a
        /// BIN chunk ending the file) and returns its JSON parsed; bin: the BIN chunk's length.</summary>
        public static object ReadGlb(byte[] b, out int bin)
        {
            int start;
            return ReadGlb(b, out bin, out start);
        }

        /// <summary>As above; binStart: where the BIN chunk's data begins in b.</summary>
        public static object ReadGlb(byte[] b, out int bin, out int binStart)
        {
            if (b.Length < 20 || Encoding.ASCII.GetString(b, 0, 4) != "glTF") throw new FormatException("not a glTF binary");
            if (BitConverter.ToUInt32(b, 4) != 2) throw new FormatException("container version " + BitConverter.ToUInt32(b, 4));
            if (BitConverter.ToUInt32(b, 8) != b.Length) throw new FormatException("header length differs from the file's");
            int jlen = (int)BitConverter.ToUInt32(b, 12);
            if (BitConverter.ToUInt32(b, 16) != 0x4E4F534Au || 20 + jlen > b.Length) throw new FormatException("no JSON chunk");
            object json = Parse(Encoding.UTF8.GetString(b, 20, jlen));
            int o = 20 + jlen;
            if (o + 8 > b.Length || BitConverter.ToUInt32(b, o + 4) != 0x004E4942u) throw new FormatException("no BIN chunk");
            bin = (int)BitConverter.ToUInt32(b, o);
            binStart = o + 8;
            if (o + 8 + bin != b.Length) throw new FormatException("BIN chunk does not end the file");
            return json;
        }
    }
}
